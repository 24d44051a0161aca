# The native Lite6 client against the emulator (free loopback ports: no root, parallel-safe).
d6_add_test(NAME test_lite6_client SOURCES test_lite6_client.cpp LIBS d6_lite6 TIMEOUT 120)
add_dependencies(test_lite6_client lite6-emu)
# armd's Lite6 driver against the emulator, where the driver is built (d6_arm present).
if(TARGET d6_lite6_driver)
  d6_add_test(NAME test_lite6_driver SOURCES test_lite6_driver.cpp LIBS d6_lite6_driver TIMEOUT 60)
  add_dependencies(test_lite6_driver lite6-emu)
endif()
# The bilateral launch with the leader's arm through the Lite6 driver and
# lite6-emu on world-L's arm (d6-launch --arms emulated), short; its own ports.
d6_add_script_test(NAME test_bilateral_emulated
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bilateral_emulated.sh ${D6_BIN_DIR} ${CMAKE_SOURCE_DIR}
  LABELS integration arm TIMEOUT 180)
# A whole bilateral run (~14 processes, several SCHED_FIFO): alone, like the others.
set_tests_properties(test_bilateral_emulated PROPERTIES RESOURCE_LOCK d6_full_stack RUN_SERIAL TRUE)
