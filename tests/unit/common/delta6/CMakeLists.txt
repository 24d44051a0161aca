# Unit tests of the Delta6 double-precision model (its CLI delta6-model:
# tests/unit/host/tools/delta6-model).
d6_add_test(NAME test_delta6 SOURCES test_delta6.c LIBS delta6 se3 m LABELS delta6)
