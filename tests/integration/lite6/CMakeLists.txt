# The native Lite6 client against the emulator (free loopback ports: no root, parallel-safe).
d6_add_test(NAME test_lite6_client SOURCES test_lite6_client.cpp LIBS d6_lite6 TIMEOUT 120)
add_dependencies(test_lite6_client lite6-emu)
# armd's Lite6 driver against the emulator, where the driver is built (d6_arm present).
if(TARGET d6_lite6_driver)
  d6_add_test(NAME test_lite6_driver SOURCES test_lite6_driver.cpp LIBS d6_lite6_driver TIMEOUT 60)
  add_dependencies(test_lite6_driver lite6-emu)
endif()
