# Shared build helpers: warning flags, sanitizers, and the functions every
# component uses to declare tests and benchmarks. One way to do each thing.

set(D6_WARNINGS -Wall -Wextra -Wshadow -Wpointer-arith -Wcast-qual -Wformat=2 -Wundef)
if(D6_WERROR)
  list(APPEND D6_WARNINGS -Werror)
endif()
add_compile_options("$<$<COMPILE_LANGUAGE:C>:-Wstrict-prototypes;-Wmissing-prototypes>")
add_compile_options(${D6_WARNINGS})

if(D6_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# d6_add_subdirectories([FOLDER])
# Subdirectories (of FOLDER, default the current folder) with their own
# CMakeLists.txt, added in name order, so each component owns its build file
# and nobody edits a shared list. CONFIGURE_DEPENDS makes an existing build
# tree notice a newly added folder.
function(d6_add_subdirectories)
  set(_base "${CMAKE_CURRENT_SOURCE_DIR}")
  set(_prefix "")
  if(ARGC GREATER 0)
    set(_base "${CMAKE_CURRENT_SOURCE_DIR}/${ARGV0}")
    set(_prefix "${ARGV0}/")
  endif()
  file(GLOB _children CONFIGURE_DEPENDS RELATIVE "${_base}" "${_base}/*/CMakeLists.txt")
  list(SORT _children)
  foreach(_c IN LISTS _children)
    get_filename_component(_d "${_c}" DIRECTORY)
    add_subdirectory("${_prefix}${_d}")
  endforeach()
endfunction()

# Properties every test gets: exit 77 = skipped, a timeout (default 300 s),
# the environment the tests read, and optional labels.
function(_d6_test_properties name timeout labels env)
  if(NOT timeout)
    set(timeout 300)
  endif()
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${timeout}
    ENVIRONMENT "D6_SOURCE_DIR=${CMAKE_SOURCE_DIR};D6_BIN_DIR=${D6_BIN_DIR};${env}")
  if(labels)
    set_tests_properties(${name} PROPERTIES LABELS "${labels}")
  endif()
endfunction()

# d6_add_test(NAME n SOURCES s... [LIBS l...] [ARGS a...] [LABELS x...] [TIMEOUT s])
# A CMocka test executable registered with CTest. Exit code 77 means
# "skipped" (the test must print why), so a test that cannot run on this
# kernel is reported as skipped, never as passed.
function(d6_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;ARGS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} cmocka)
  set_target_properties(${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} ${T_ARGS})
  _d6_test_properties(${T_NAME} "${T_TIMEOUT}" "${T_LABELS}" "CMOCKA_MESSAGE_OUTPUT=STDOUT")
endfunction()

# d6_add_script_test(NAME n COMMAND cmd... [LABELS x...] [TIMEOUT s])
# A test that is a command (shell or Python peer check). Exit 77 = skipped.
function(d6_add_script_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  add_test(NAME ${T_NAME} COMMAND ${T_COMMAND})
  _d6_test_properties(${T_NAME} "${T_TIMEOUT}" "${T_LABELS}" "D6_PYTHON=${D6_PYTHON}")
endfunction()

# d6_add_bench(NAME bench-xyz SOURCES s... [LIBS l...])
# A benchmark executable. `make bench` runs every bench-* in the bench build and
# each prints lines of the form `name: value unit`.
function(d6_add_bench)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} d6_bench_util)
  set_target_properties(${B_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()
