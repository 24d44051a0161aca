# Teleop over DDS through d6-server on loopback: each case its own PKI (in the
# build tree) and its own DDS domain id; the sanitizer build uses other ids so
# both builds may run at once.
if(NOT TARGET d6-server)
  return()
endif()
set(_domain 100)
if(D6_SANITIZE)
  set(_domain 120)
endif()
foreach(_case relay unauthenticated permissions expired second_leader silent_side validation net_switch storage_kill9
              server_restart)
  d6_add_script_test(NAME dds_${_case}
    COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dds_test.py ${_case}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${_case} ${_domain}
    TIMEOUT 180 LABELS integration dds)
  math(EXPR _domain "${_domain} + 1")
endforeach()
# The server and the two sides in three network namespaces joined by veth
# pairs (root only; skipped with the reason elsewhere).
d6_add_script_test(NAME dds_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns.sh ${D6_BIN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work/netns 6
  TIMEOUT 120 LABELS integration dds)
d6_add_script_test(NAME dds_server_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/server_cli.sh $<TARGET_FILE:d6-server>
  TIMEOUT 30 LABELS integration dds)

# The real nodes with --teleop dds: the whole simulated bilateral run through
# the secured server (sim/launch/bilateral-dds.yaml, a short one), and the
# server killed and restarted under the running nodes. Own DDS domains
# (110-111; 130-131 in the sanitizer build) and their own LCM ports.
set(_domain 110)
set(_build normal)
if(D6_SANITIZE)
  set(_domain 130)
  set(_build sanitize)
endif()
d6_add_script_test(NAME dds_bilateral_launch
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bilateral_dds_launch.sh ${D6_BIN_DIR} ${CMAKE_SOURCE_DIR} ${_domain} ${_build}
  TIMEOUT 180 LABELS integration dds)
math(EXPR _domain "${_domain} + 1")
d6_add_script_test(NAME dds_nodes_server_restart
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/nodes_restart.py ${D6_BIN_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/nodes_restart ${_domain} ${_build}
  TIMEOUT 240 LABELS integration dds)
# The bilateral run across three network namespaces (sim/launch/bilateral-dds-netns.yaml;
# root only, skipped with the reason elsewhere).
d6_add_script_test(NAME dds_netns_bilateral
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_bilateral.sh ${D6_BIN_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work/netns_bilateral 12 ${_build}
  TIMEOUT 300 LABELS integration dds)
# Each full-stack run brings up ~12 processes, several SCHED_FIFO at 150 Hz-1 kHz:
# two at once on a 2-core machine starve the SCHED_OTHER ones (a server still
# loading its libraries when the run ends). One at a time (with test_bilateral_launch).
set_tests_properties(dds_bilateral_launch dds_nodes_server_restart dds_netns_bilateral PROPERTIES RESOURCE_LOCK d6_full_stack RUN_SERIAL TRUE)
