d6_add_fuzz_target(NAME can SOURCES fuzz_can.c LIBS d6_can_phys)
