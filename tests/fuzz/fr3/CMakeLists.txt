d6_add_fuzz_target(NAME fr3 SOURCES fuzz_fr3.cpp LIBS d6_fr3)
