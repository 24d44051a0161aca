d6_add_test(NAME test_can_codec SOURCES test_can_codec.c LIBS d6_can_codec d6_can_phys)
# The generator of the codec's message tables (common/can/gen_dbc.py) against
# cantools' reading of the DBC, and on DBCs the codec cannot follow.
d6_add_script_test(NAME test_can_dbc_gen
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_gen_dbc.py ${CMAKE_SOURCE_DIR}/common/can/gen_dbc.py
          ${CMAKE_SOURCE_DIR}/proto/delta6.dbc
  LABELS can)
