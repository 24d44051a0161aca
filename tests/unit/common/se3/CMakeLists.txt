d6_add_test(NAME test_se3 SOURCES test_se3.c LIBS se3 TIMEOUT 60)
