# Peer check: delta6-model against the public Delta6 Python SDK (read at test
# time from the path in $D6_DELTA6_SDK only; skipped when it is not set).
d6_add_script_test(NAME peer_delta6_sdk
  COMMAND ${D6_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sdk_peer.py $<TARGET_FILE:delta6-model>
  LABELS delta6 peer)
