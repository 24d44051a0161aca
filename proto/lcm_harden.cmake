# Run after lcm-gen (proto/lcm.cmake): cmake -DDIR=<lcm-gen output> -P lcm_harden.cmake
# lcm-gen 1.3's C++ string decoder checks a string's length field only
# against the bytes left: a length of 0 or less reaches
# std::string::assign(p, len - 1), which throws for 0 and most negatives and,
# for INT32_MIN, overflows to INT32_MAX and reads 2 GB past the buffer. This
# adds the missing lower bound to each generated string decode (the length
# counts the NUL, so a valid one is >= 1), and fails the build if a string
# decode is left without it.
file(GLOB _headers "${DIR}/d6lcm/*.hpp")
foreach(_h IN LISTS _headers)
  file(READ "${_h}" _s)
  string(REGEX REPLACE "if\\((__[A-Za-z0-9_]+_len__) > maxlen - pos\\) return -1;"
                       "if(\\1 <= 0 || \\1 > maxlen - pos) return -1;" _t "${_s}")
  string(REGEX MATCHALL "\\.assign\\(" _assigns "${_t}")
  string(REGEX MATCHALL "_len__ <= 0 \\|\\| " _guards "${_t}")
  list(LENGTH _assigns _na)
  list(LENGTH _guards _ng)
  if(NOT _na EQUAL _ng)
    message(FATAL_ERROR "lcm_harden: ${_h}: ${_na} string decodes, ${_ng} with a length check (lcm-gen's output changed?)")
  endif()
  if(NOT _t STREQUAL _s)
    file(WRITE "${_h}" "${_t}")
  endif()
endforeach()
