d6_add_fuzz_target(NAME fw_app SOURCES fuzz_fw_app.c LIBS d6_app)
