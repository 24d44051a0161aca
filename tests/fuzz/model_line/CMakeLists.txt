d6_add_fuzz_target(NAME model_line SOURCES fuzz_model_line.c LIBS d6cli_line)
