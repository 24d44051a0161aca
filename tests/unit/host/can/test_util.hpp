#pragma once
// Helpers shared by the host CAN tests.
#include <unistd.h>

#include <cstdint>
#include <string>

namespace d6test {
/// A udp bus URI private to this test process (port from the pid), so that
/// parallel tests and other users of the machine do not share a bus.
inline std::string private_bus(int offset) {
  const int port = 20000 + static_cast<int>(getpid() % 20000) * 2 + offset % 2;
  return "udp:239.255.6." + std::to_string(10 + offset / 2 % 200) + ":" + std::to_string(port);
}
}  // namespace d6test
