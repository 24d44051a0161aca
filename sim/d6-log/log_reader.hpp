#pragma once
/// @file log_reader.hpp
/// Reading an LCM log (lcm-logger's format) with liblcm's lcm_eventlog_* C
/// API, and naming the d6lcm type of a message by its LCM fingerprint.
#include <lcm/eventlog.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/lcm_decode.hpp"

namespace d6log {

struct LogError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Event {
  int64_t timestamp_us = 0;  ///< the logger's receive time
  std::string channel;
  std::vector<uint8_t> data;
};

class LogReader {
 public:
  /// Throws LogError when the file cannot be opened.
  explicit LogReader(const std::string &path);
  ~LogReader();
  LogReader(const LogReader &) = delete;
  LogReader &operator=(const LogReader &) = delete;
  /// The next event; false at the end of the log or at a cut (a truncated last
  /// event is not returned: the log reads up to the cut).
  bool next(Event &e);
  /// True when the log ended inside an event (bytes left after the last whole one).
  bool truncated() const;

 private:
  lcm_eventlog_t *log_ = nullptr;
  int64_t size_ = 0;
  int64_t good_end_ = 0;  ///< file offset after the last whole event
};

/// Appends e to a log opened for writing (lcm_eventlog_create "w") as event
/// number eventnum. False when it cannot be written (or is too long for the
/// format's 32-bit lengths).
bool write_event(lcm_eventlog_t *log, int64_t eventnum, const Event &e);

/// The 8-byte LCM fingerprint that starts every encoded message (0 if shorter).
int64_t fingerprint(const std::vector<uint8_t> &data);
/// The d6lcm type with that fingerprint ("" if none).
std::string type_name(int64_t fp);

/// Decodes data as T when its fingerprint is T's and it is one whole,
/// canonical T (d6::rt::decode_exact: a corrupt string can't crash d6-log).
template <class T>
bool decode_as(const std::vector<uint8_t> &data, T &out) {
  if (fingerprint(data) != T::getHash()) return false;
  return d6::rt::decode_exact(out, data.data(), data.size());
}

}  // namespace d6log
