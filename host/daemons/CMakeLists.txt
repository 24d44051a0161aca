# The host daemons, one folder each: delta6d (one Delta6 sensor's CAN port),
# armd (one arm), d6-server (the teleop server over DDS).
d6_add_subdirectories()
