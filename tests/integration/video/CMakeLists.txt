# The video relay on loopback: d6-camera -> d6-server -> d6-view, each case its
# own PKI and DDS domain id (the sanitizer build uses other ids).
if(NOT TARGET d6-view)
  return()
endif()
set(_domain 140)
if(D6_SANITIZE)
  set(_domain 150)
endif()
foreach(_case relay corrupt no_video oversize window)
  d6_add_script_test(NAME video_${_case}
    COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/video_test.py ${_case}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${_case} ${_domain}
    TIMEOUT 180 LABELS integration video)
  math(EXPR _domain "${_domain} + 1")
endforeach()
