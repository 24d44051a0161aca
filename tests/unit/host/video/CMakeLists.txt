# Unit tests of d6_video: the pixel timecode through JPEG, corrupt strips and
# corrupt JPEG payloads.
if(NOT TARGET d6_video)
  return()
endif()
d6_add_test(NAME test_video_timecode SOURCES test_video_timecode.cpp LIBS d6_video LABELS video TIMEOUT 300)
