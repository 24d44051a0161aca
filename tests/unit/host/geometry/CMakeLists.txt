# Unit tests of the header-only pose helpers (host/geometry).
if(NOT TARGET d6_geometry)
  return()
endif()
d6_add_test(NAME test_geometry SOURCES test_geometry.cpp LIBS d6_geometry LABELS geometry)
