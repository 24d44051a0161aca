#pragma once
/// @file session_log.hpp
/// One LCM log file per session (liblcm's lcm_eventlog C API, so
/// lcm-logplayer and the LCM tools read it): every message the server relays,
/// with its content (TELEOP_SETPOINT / TELEOP_FEEDBACK at its forward time)
/// and a d6lcm::server_relay_t record (SERVER_RELAY: direction, outcome, seq,
/// source, receive and forward times) for every message received, forwarded
/// or not. The file is flushed at most flush_period after a write, so a kill -9
/// loses at most that much; a file cut mid-record reads up to the cut (each
/// record is self-delimiting, the reader stops at a short one).
#include <lcm/eventlog.h>

#include <cstdint>
#include <string>
#include <vector>

namespace d6::server {

class SessionLog {
 public:
  /// Opens (appends to) path. Throws std::runtime_error naming the file.
  SessionLog(const std::string &path, int64_t flush_period_ns);
  ~SessionLog();
  SessionLog(const SessionLog &) = delete;
  SessionLog &operator=(const SessionLog &) = delete;

  /// Encodes msg (an lcm-gen C++ type) and writes it on channel.
  template <class T>
  bool write(const std::string &channel, const T &msg, int64_t now_ns) {
    const int n = msg.getEncodedSize();
    buf_.resize(static_cast<size_t>(n));
    if (msg.encode(buf_.data(), 0, n) != n) return false;
    return write_raw(channel, buf_.data(), n, now_ns);
  }
  bool write_raw(const std::string &channel, const void *data, int size, int64_t now_ns);
  /// Flushes when the flush period has passed since the first unflushed write.
  void maybe_flush(int64_t now_ns);
  void flush();
  /// When the next flush is due (INT64_MAX if nothing is pending).
  int64_t flush_due_ns() const;
  const std::string &path() const { return path_; }
  uint64_t records() const { return records_; }
  uint64_t write_errors() const { return errors_; }

 private:
  std::string path_;
  lcm_eventlog_t *log_ = nullptr;
  int64_t flush_period_ns_;
  int64_t pending_since_ns_ = -1;
  uint64_t records_ = 0, errors_ = 0;
  std::vector<uint8_t> buf_;
};

/// Reads every complete record of an LCM log (for tests and tools): calls
/// fn(channel, data, size, timestamp_us) and returns the count.
template <class Fn>
long read_log(const std::string &path, Fn fn) {
  lcm_eventlog_t *l = lcm_eventlog_create(path.c_str(), "r");
  if (!l) return -1;
  long n = 0;
  while (lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(l)) {
    fn(std::string(e->channel, static_cast<size_t>(e->channellen)), e->data, e->datalen, e->timestamp);
    lcm_eventlog_free_event(e);
    ++n;
  }
  lcm_eventlog_destroy(l);
  return n;
}

}  // namespace d6::server
