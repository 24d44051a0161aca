# Unit tests of host/runtime: config (keys named in errors), histogram,
# periodic loop, and the LCM bus's counted typed subscriptions.
d6_add_test(NAME test_runtime_config SOURCES test_runtime_config.cpp LIBS d6_runtime)
d6_add_test(NAME test_runtime_stats SOURCES test_runtime_stats.cpp LIBS d6_runtime)
d6_add_test(NAME test_runtime_bus SOURCES test_runtime_bus.cpp LIBS d6_runtime)
d6_add_test(NAME test_runtime_realtime SOURCES test_runtime_realtime.cpp LIBS d6_runtime)
