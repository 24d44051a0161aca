d6_add_fuzz_target(NAME counts SOURCES fuzz_counts.c LIBS d6_counts_line)
