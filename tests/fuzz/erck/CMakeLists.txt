d6_add_fuzz_target(NAME erck SOURCES fuzz_erck.c LIBS d6_erck)
