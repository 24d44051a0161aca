# The host daemons: delta6d (one Delta6 sensor's CAN port) and armd (one arm).
d6_add_subdirectories()
