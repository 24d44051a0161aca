# Unit tests of the Delta6 double-precision model and its CLI.
d6_add_test(NAME test_delta6 SOURCES test_delta6.c LIBS delta6 se3 m LABELS delta6)
d6_add_script_test(NAME test_delta6_model_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_delta6_model_cli.sh $<TARGET_FILE:delta6-model>
  LABELS delta6)
