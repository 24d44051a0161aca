#include "log_reader.hpp"

#include <climits>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "d6lcm_csv.hpp"

namespace d6log {

LogReader::LogReader(const std::string &path) {
  struct stat st{};
  if (stat(path.c_str(), &st) != 0) throw LogError("cannot open " + path + ": " + std::strerror(errno));
  size_ = static_cast<int64_t>(st.st_size);
  log_ = lcm_eventlog_create(path.c_str(), "r");
  if (!log_) throw LogError("cannot open " + path + " as an LCM log: " + std::strerror(errno));
}

LogReader::~LogReader() {
  if (log_) lcm_eventlog_destroy(log_);
}

bool LogReader::next(Event &e) {
  lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log_);
  if (!ev) return false;
  e.timestamp_us = ev->timestamp;
  e.channel.assign(ev->channel, static_cast<size_t>(ev->channellen));
  const auto *d = static_cast<const uint8_t *>(ev->data);
  e.data.assign(d, d + ev->datalen);
  // Header: sync word, event number, timestamp (8 each but the sync: 4+8+8), lengths (4+4).
  good_end_ += 4 + 8 + 8 + 4 + 4 + ev->channellen + ev->datalen;
  lcm_eventlog_free_event(ev);
  return true;
}

bool write_event(lcm_eventlog_t *log, int64_t eventnum, const Event &e) {
  if (e.channel.size() > INT32_MAX || e.data.size() > INT32_MAX) return false;
  lcm_eventlog_event_t ev{};
  ev.eventnum = eventnum;
  ev.timestamp = e.timestamp_us;
  ev.channellen = static_cast<int32_t>(e.channel.size());
  ev.datalen = static_cast<int32_t>(e.data.size());
  ev.channel = const_cast<char *>(e.channel.data());
  ev.data = const_cast<uint8_t *>(e.data.data());
  return lcm_eventlog_write_event(log, &ev) == 0;
}

bool LogReader::truncated() const { return good_end_ < size_; }

int64_t fingerprint(const std::vector<uint8_t> &data) {
  if (data.size() < 8) return 0;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | data[static_cast<size_t>(i)];
  return static_cast<int64_t>(v);
}

std::string type_name(int64_t fp) {
  std::string name;
  for_each_type([&](const auto *t) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(t)>>;
    if (T::getHash() == fp) name = T::getTypeName();
  });
  return name;
}

}  // namespace d6log
