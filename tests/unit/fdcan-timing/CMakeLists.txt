d6_add_test(NAME test-fdcan-timing SOURCES test_fdcan_timing.c LIBS d6_fdcan_timing)
