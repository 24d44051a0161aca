d6_add_test(NAME test_fw_app SOURCES test_fw_app.c LIBS d6_app d6_can_phys delta6 m)
d6_add_test(NAME test_counts_line SOURCES test_counts_line.c LIBS d6_counts_line)
