d6_add_fuzz_target(NAME d6fix SOURCES fuzz_d6fix.c LIBS d6fix)
