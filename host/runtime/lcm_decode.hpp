#pragma once
/// @file lcm_decode.hpp
/// The one way this project decodes an LCM message from untrusted bytes.
///
/// lcm-gen's C++ decoders (LCM 1.3) are not safe on garbage by themselves:
/// a string whose length field is 0 or negative is assigned with a length of
/// SIZE_MAX (std::length_error escapes the decoder, and through LCM's C
/// callback it terminates the process; INT32_MIN even overflows to a 2 GB
/// read, which proto/lcm_harden.cmake now refuses in the generated code),
/// and a string holding a NUL, or whose
/// last byte is not the NUL, decodes to a value that the encoder writes
/// differently (it uses strlen), so the message a handler sees is not the one
/// sent and re-publishing it sends bytes that do not decode. decode_exact
/// accepts the bytes only when they decode whole, without an exception, and
/// are exactly T's own encoding of the result.
#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>

namespace d6::rt {

/// Decodes size bytes at data as T. True only when they are one whole,
/// canonical T (see above); on false, msg is unspecified (don't use it).
/// scratch is the caller's re-encoding buffer (kept to avoid allocating).
template <class T>
bool decode_exact(T &msg, const void *data, size_t size, std::vector<uint8_t> &scratch) {
  if (size > static_cast<size_t>(INT32_MAX)) return false;
  const int n = static_cast<int>(size);
  try {
    if (msg.decode(data, 0, n) != n) return false;
  } catch (const std::exception &) {
    return false;
  }
  if (msg.getEncodedSize() != n) return false;
  scratch.resize(size);
  if (msg.encode(scratch.data(), 0, n) != n) return false;
  return std::memcmp(scratch.data(), data, size) == 0;
}

template <class T>
bool decode_exact(T &msg, const void *data, size_t size) {
  std::vector<uint8_t> scratch;
  return decode_exact(msg, data, size, scratch);
}

}  // namespace d6::rt
