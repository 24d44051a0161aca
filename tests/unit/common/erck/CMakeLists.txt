d6_add_test(NAME test_erck SOURCES test_erck.c LIBS d6_erck)
