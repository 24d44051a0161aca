d6_add_test(NAME test_fdcan_timing SOURCES test_fdcan_timing.c LIBS d6_fdcan_timing)
