# Unit tests of the network emulation model (host/netem, d6_netem).
d6_add_test(NAME test_netem SOURCES test_netem.cpp LIBS d6_netem LABELS control TIMEOUT 120)
