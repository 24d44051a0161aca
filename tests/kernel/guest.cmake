# d6_add_guest_test(): a test that runs inside Debian's kernel under QEMU
# (tests/kernel/run-in-guest), where SocketCAN and vcan exist. Included by the
# components whose tests need a real kernel; label `kernel`.
include_guard(GLOBAL)

set(D6_KERNEL_CACHE "${CMAKE_SOURCE_DIR}/build/kernel-cache" CACHE PATH
    "Where tests/kernel/kernel-fetch keeps the unpacked Debian kernel package")

# d6_add_guest_test(NAME n SCRIPT guest.sh [BINS exe...] [FILES f...] [ARGS a...]
#                   [CHECK "host command"] [LABELS x...] [TIMEOUT s])
# Boots the guest with BINS (and their libraries) and FILES at their own paths
# and runs SCRIPT ARGS there with busybox sh; its exit status is the test's.
# CHECK: a host command run afterwards (bash -c) on the files the script left
# in $D6_GUEST_OUT (same variable on the host); its status decides then.
# The boot is bounded at TIMEOUT - 20 s (default TIMEOUT 300). Guests take
# the `qemu-guest` resource lock: one at a time, so that TCG's slowness on a
# shared machine does not pile up; other tests run beside them.
function(d6_add_guest_test)
  cmake_parse_arguments(T "" "NAME;SCRIPT;TIMEOUT;CHECK" "BINS;FILES;ARGS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  math(EXPR _guest_s "${T_TIMEOUT} - 20")
  set(_cmd bash ${CMAKE_SOURCE_DIR}/tests/kernel/run-in-guest --cache ${D6_KERNEL_CACHE} --timeout ${_guest_s})
  if(T_CHECK)
    list(APPEND _cmd --check "${T_CHECK}")
  endif()
  foreach(_b IN LISTS T_BINS)
    list(APPEND _cmd --bin ${_b})
  endforeach()
  foreach(_f IN LISTS T_FILES)
    list(APPEND _cmd --file ${_f})
  endforeach()
  d6_add_script_test(NAME ${T_NAME} COMMAND ${_cmd} -- ${T_SCRIPT} ${T_ARGS}
    LABELS kernel ${T_LABELS} TIMEOUT ${T_TIMEOUT})
  # RUN_SERIAL: TCG takes a whole core; beside another test on 2 cores the guest
  # drops CAN frames (the sanitizer build most of all).
  set_tests_properties(${T_NAME} PROPERTIES RESOURCE_LOCK qemu-guest RUN_SERIAL TRUE)
endfunction()
