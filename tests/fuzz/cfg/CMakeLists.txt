d6_add_fuzz_target(NAME cfg SOURCES fuzz_cfg.c LIBS d6cfg)
