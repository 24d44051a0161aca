# Unit tests of the simulator's core (sim/d6sim, d6sim_core): config loader
# and sweep analysis helpers.
d6_add_test(NAME test_sim_config SOURCES test_sim_config.cpp LIBS d6sim_core)
d6_add_test(NAME test_sim_analysis SOURCES test_sim_analysis.cpp LIBS d6sim_core)
