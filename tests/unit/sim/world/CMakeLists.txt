# Unit tests of the simulated world (sim/world, sim_world): arm servo model,
# Delta6 compliance and sensing, contact, hand, gripper models.
d6_add_test(NAME test_sim_arm SOURCES test_sim_arm.cpp LIBS sim_world)
d6_add_test(NAME test_sim_compliance SOURCES test_sim_compliance.cpp LIBS sim_world)
d6_add_test(NAME test_sim_gripper SOURCES test_sim_gripper.cpp LIBS sim_world)
