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

# The fuzz build (`make fuzz`, clang): everything instrumented for libFuzzer
# and ASan + UBSan; only the fuzz targets (target fuzz_all) are built there.
if(D6_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "D6_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# d6_add_subdirectories([FOLDER])
# The folders below FOLDER (default the current folder) that own a build
# file, so each component owns its CMakeLists.txt and nobody edits a shared
# list. One rule for the whole tree: a folder with a CMakeLists.txt is added
# (and owns everything below it: it calls d6_add_subdirectories() itself if
# it has such folders, as host/arm does); a folder without one is descended
# into, so tests/unit/host/arm/fr3 or tests/bench/common/can need no build
# file in tests/unit/host or tests/bench/common. Added in path order.
# CONFIGURE_DEPENDS makes an existing build tree notice a new build file.
function(d6_add_subdirectories)
  set(_base "${CMAKE_CURRENT_SOURCE_DIR}")
  set(_prefix "")
  if(ARGC GREATER 0)
    set(_base "${CMAKE_CURRENT_SOURCE_DIR}/${ARGV0}")
    set(_prefix "${ARGV0}/")
  endif()
  file(GLOB_RECURSE _files CONFIGURE_DEPENDS RELATIVE "${_base}" "${_base}/*/CMakeLists.txt")
  set(_dirs "")
  foreach(_f IN LISTS _files)
    get_filename_component(_d "${_f}" DIRECTORY)
    list(APPEND _dirs "${_d}")
  endforeach()
  list(SORT _dirs)
  foreach(_d IN LISTS _dirs)
    # Below another folder with a build file: that file decides.
    set(_owned FALSE)
    foreach(_a IN LISTS _dirs)
      string(FIND "${_d}" "${_a}/" _at)
      if(_at EQUAL 0)
        set(_owned TRUE)
        break()
      endif()
    endforeach()
    if(NOT _owned)
      add_subdirectory("${_prefix}${_d}")
    endif()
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

# d6_add_fuzz_target(NAME n SOURCES s... [LIBS l...])
# A fuzz target fuzz_<n> (tests/fuzz/README.md): SOURCES define
# LLVMFuzzerTestOneInput and d6_fuzz_seeds (tests/fuzz/fuzz.h). In the fuzz
# build (D6_FUZZ, clang) it links libFuzzer; in every other build it links the
# replay driver and CTest replays its corpus tests/fuzz/corpus/<n>/ (plus
# fixed-seed mutations of each file) as the test fuzz_replay_<n>.
set(D6_FUZZ_DIR "${CMAKE_CURRENT_LIST_DIR}/../../tests/fuzz")
get_filename_component(D6_FUZZ_DIR "${D6_FUZZ_DIR}" ABSOLUTE)
function(d6_add_fuzz_target)
  cmake_parse_arguments(F "" "NAME" "SOURCES;LIBS" ${ARGN})
  set(_t fuzz_${F_NAME})
  if(D6_FUZZ)
    add_executable(${_t} ${F_SOURCES} ${D6_FUZZ_DIR}/libfuzzer_support.c)
    target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${_t} ${F_SOURCES} ${D6_FUZZ_DIR}/replay_main.c)
  endif()
  target_include_directories(${_t} PRIVATE ${D6_FUZZ_DIR} ${CMAKE_SOURCE_DIR}/tests/util)
  target_link_libraries(${_t} PRIVATE ${F_LIBS})
  set_target_properties(${_t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  if(NOT TARGET fuzz_all)
    add_custom_target(fuzz_all)
  endif()
  add_dependencies(fuzz_all ${_t})
  if(NOT D6_FUZZ)
    add_test(NAME fuzz_replay_${F_NAME} COMMAND ${_t} ${D6_FUZZ_DIR}/corpus/${F_NAME})
    _d6_test_properties(fuzz_replay_${F_NAME} "" "fuzz" "")
  endif()
endfunction()
