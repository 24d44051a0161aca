# Unit tests of the control library (d6_control), and the teleop pipeline
# through the network emulation model (d6_netem). CMocka from C++.
if(NOT TARGET d6_control)
  return()
endif()
foreach(_t notch admittance render leader pid follower coupling watchdog)
  d6_add_test(NAME test_control_${_t} SOURCES test_${_t}.cpp LIBS d6_control LABELS control TIMEOUT 120)
endforeach()
d6_add_test(NAME test_control_teleop_pipeline SOURCES test_teleop_pipeline.cpp LIBS d6_control d6_netem LABELS control TIMEOUT 120)
