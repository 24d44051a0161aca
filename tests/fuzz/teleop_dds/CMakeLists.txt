d6_add_fuzz_target(NAME teleop_dds SOURCES fuzz_teleop_dds.cpp LIBS d6_teleop)
