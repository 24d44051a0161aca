d6_add_fuzz_target(NAME lcm_bus SOURCES fuzz_lcm_bus.cpp LIBS d6_runtime)
