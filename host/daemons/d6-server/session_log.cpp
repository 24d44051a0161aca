#include "session_log.hpp"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace d6::server {

SessionLog::SessionLog(const std::string &path, int64_t flush_period_ns) : path_(path), flush_period_ns_(flush_period_ns) {
  log_ = lcm_eventlog_create(path.c_str(), "a");
  if (!log_) throw std::runtime_error("cannot open the session log '" + path + "': " + std::strerror(errno));
}

SessionLog::~SessionLog() {
  if (log_) {
    flush();
    lcm_eventlog_destroy(log_);
  }
}

bool SessionLog::write_raw(const std::string &channel, const void *data, int size, int64_t now_ns) {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  lcm_eventlog_event_t e{};
  e.eventnum = static_cast<int64_t>(records_);
  e.timestamp = static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
  e.channellen = static_cast<int32_t>(channel.size());
  e.datalen = size;
  e.channel = const_cast<char *>(channel.c_str());
  e.data = const_cast<void *>(data);
  if (lcm_eventlog_write_event(log_, &e) != 0) {
    ++errors_;
    return false;
  }
  ++records_;
  if (pending_since_ns_ < 0) pending_since_ns_ = now_ns;
  maybe_flush(now_ns);
  return true;
}

void SessionLog::maybe_flush(int64_t now_ns) {
  if (pending_since_ns_ >= 0 && now_ns - pending_since_ns_ >= flush_period_ns_) flush();
}

void SessionLog::flush() {
  if (pending_since_ns_ < 0) return;
  if (std::fflush(log_->f) != 0) ++errors_;
  pending_since_ns_ = -1;
}

int64_t SessionLog::flush_due_ns() const {
  return pending_since_ns_ < 0 ? INT64_MAX : pending_since_ns_ + flush_period_ns_;
}

}  // namespace d6::server
