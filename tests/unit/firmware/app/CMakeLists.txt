# Unit tests of the sensor application's core (firmware/app, d6_app).
d6_add_test(NAME test_fw_app SOURCES test_fw_app.c LIBS d6_app d6_can_phys delta6 m)
