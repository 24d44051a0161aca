# Unit tests of host/arm: the guard (properties over random targets, fixed
# seed), the sim driver against an in-test UDP peer, the fr3 driver.
d6_add_test(NAME test_arm_guard SOURCES test_guard.cpp LIBS d6_arm LABELS arm TIMEOUT 120)
d6_add_test(NAME test_arm_sim_driver SOURCES test_sim_driver.cpp LIBS d6_arm LABELS arm TIMEOUT 60)
# armd's fr3 driver (fr3_driver.cpp, on d6_arm_registry) against the in-test
# FCI peer (tests/util/fci_peer.hpp).
d6_add_test(NAME test_fr3_driver SOURCES test_fr3_driver.cpp LIBS d6_arm_registry LABELS arm TIMEOUT 120)
# The drivers' folders (fr3/, lite6/), as in host/arm.
d6_add_subdirectories()
