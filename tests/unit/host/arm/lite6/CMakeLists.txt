# Unit tests of the Lite6 protocol codec and pose conventions (host/arm/lite6).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
d6_add_test(NAME test_lite6_protocol SOURCES test_lite6_protocol.cpp LIBS d6_lite6 Eigen3::Eigen)
