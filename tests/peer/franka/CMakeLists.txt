# The FR3 driver against franka-sim (pinned in scripts/requirements-franka.txt,
# its own venv .venv-franka made by scripts/setup; skipped with the reason when
# that venv is not there). Each run serves on a loopback address of its own.
add_executable(fr3_sim_check fr3_sim_check.cpp)
target_link_libraries(fr3_sim_check PRIVATE d6_arm_registry)
set_target_properties(fr3_sim_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
d6_add_script_test(NAME peer_franka_sim
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_franka_sim.py --check $<TARGET_FILE:fr3_sim_check>
  LABELS arm TIMEOUT 300)
# The Franka Hand's request bytes: ours equal those of Franka's own client (pylibfranka).
d6_add_script_test(NAME peer_franka_hand_bytes
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_hand_bytes.py --check $<TARGET_FILE:fr3_sim_check>
  LABELS arm TIMEOUT 120)
# franka-sim (MuJoCo) takes about a core at 0.5x real time: alone, so that the
# timing-bound tests beside it are not starved, and it is not either.
if(TEST peer_franka_sim)
  set_tests_properties(peer_franka_sim PROPERTIES RUN_SERIAL TRUE)
endif()
