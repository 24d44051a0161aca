# Short runs of each d6sim experiment checking the paper's claims with
# tolerances (few frequencies, short windows: a few seconds even under ASan),
# and the CLI's error handling.
d6_add_test(NAME test_sim_leader_claims SOURCES test_sim_leader_claims.cpp LIBS d6sim_core TIMEOUT 600)
d6_add_test(NAME test_sim_follower_claims SOURCES test_sim_follower_claims.cpp LIBS d6sim_core TIMEOUT 600)
d6_add_test(NAME test_sim_bilateral_claims SOURCES test_sim_bilateral_claims.cpp LIBS d6sim_core TIMEOUT 600)
d6_add_script_test(NAME test_sim_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_cli.sh ${D6_BIN_DIR}/d6sim)
# Every experiment's metrics.json and CSV traces are those recorded before the
# loop wiring moved into host/nodes (metrics-baseline/, metrics_cases.txt).
d6_add_script_test(NAME test_sim_metrics_unchanged TIMEOUT 600
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_metrics_unchanged.sh ${D6_BIN_DIR}/d6sim)
