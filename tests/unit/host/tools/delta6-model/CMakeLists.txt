# Script tests of delta6-model (host/tools/delta6-model): the double model's
# line filter, and `--fixed` (the fixed-point pipeline) against it.
d6_add_script_test(NAME test_delta6_model_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_delta6_model_cli.sh $<TARGET_FILE:delta6-model>
  LABELS delta6)
d6_add_script_test(NAME test_delta6_model_fixed
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_delta6_model_fixed.sh $<TARGET_FILE:delta6-model>
  LABELS d6fix)
