# Unit tests of the POSIX port's encoder-count input (firmware/posix, d6_counts_line).
d6_add_test(NAME test_counts_line SOURCES test_counts_line.c LIBS d6_counts_line)
