d6_add_test(NAME test-erck SOURCES test_erck.c LIBS d6_erck)
