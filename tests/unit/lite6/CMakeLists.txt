# Unit tests of the Lite6 protocol codec (host/arm/lite6/protocol.hpp).
d6_add_test(NAME test_lite6_protocol SOURCES test_lite6_protocol.cpp LIBS d6_lite6)
