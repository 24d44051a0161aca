# Unit tests of the simulation: arm servo model, Delta6 compliance and sensing,
# contact, hand, gripper models, config loader, analysis helpers.
d6_add_test(NAME test_sim_arm SOURCES test_sim_arm.cpp LIBS sim_world)
d6_add_test(NAME test_sim_compliance SOURCES test_sim_compliance.cpp LIBS sim_world)
d6_add_test(NAME test_sim_config SOURCES test_sim_config.cpp LIBS d6sim_core)
d6_add_test(NAME test_sim_analysis SOURCES test_sim_analysis.cpp LIBS d6sim_core)
d6_add_test(NAME test_sim_gripper SOURCES test_sim_gripper.cpp LIBS sim_world)
