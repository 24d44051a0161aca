# Unit tests of host/arm/fr3 (d6_fr3): the FCI v10 codec (round trips,
# malformed and truncated packets), the interpolator (properties over random
# target sequences, fixed seed) and the client against an in-test FCI peer.
d6_add_test(NAME test_fr3_fci SOURCES test_fci.cpp LIBS d6_fr3 LABELS arm TIMEOUT 60)
d6_add_test(NAME test_fr3_interp SOURCES test_interp.cpp LIBS d6_fr3 LABELS arm TIMEOUT 120)
d6_add_test(NAME test_fr3_client SOURCES test_client.cpp LIBS d6_fr3 LABELS arm TIMEOUT 120)
d6_add_test(NAME test_fr3_hand SOURCES test_hand.cpp LIBS d6_arm_registry LABELS arm TIMEOUT 120)
