d6_add_test(NAME test_can_codec SOURCES test_can_codec.c LIBS d6_can_codec d6_can_phys)
