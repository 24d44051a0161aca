d6_add_test(NAME test_d6cfg SOURCES test_d6cfg.c LIBS d6cfg)
