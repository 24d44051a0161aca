d6_add_fuzz_target(NAME lite6 SOURCES fuzz_lite6.cpp LIBS d6_lite6)
