d6_add_fuzz_target(NAME sim_params SOURCES fuzz_sim_params.cpp LIBS d6sim_config)
