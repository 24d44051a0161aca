# Unit tests of d6-server's session rules and session log (d6_server). CMocka from C++.
if(NOT TARGET d6_server)
  return()
endif()
d6_add_test(NAME test_server_sessions SOURCES test_server_sessions.cpp LIBS d6_server LABELS teleop TIMEOUT 60)
