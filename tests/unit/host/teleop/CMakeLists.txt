# Unit tests of d6_teleop (validation, conversions). CMocka from C++.
if(NOT TARGET d6_teleop)
  return()
endif()
d6_add_test(NAME test_teleop_validate SOURCES test_teleop_validate.cpp LIBS d6_teleop LABELS teleop TIMEOUT 60)
