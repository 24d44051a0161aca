# Unit tests of host/arm (d6_arm): the guard (properties over random targets,
# fixed seed) and the sim driver against an in-test UDP peer.
d6_add_test(NAME test_arm_guard SOURCES test_guard.cpp LIBS d6_arm LABELS arm TIMEOUT 120)
d6_add_test(NAME test_arm_sim_driver SOURCES test_sim_driver.cpp LIBS d6_arm LABELS arm TIMEOUT 60)
