#pragma once
/// @file bus.hpp
/// The intra-host LCM bus of one process: one lcm::LCM per URL, typed
/// publish, and typed subscriptions that decode themselves so that a
/// garbage, truncated or wrongly typed message (LCM's fingerprint), or one
/// that is not its type's own encoding (decode_exact, lcm_decode.hpp), is
/// dropped and counted per channel instead of reaching a handler.
#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/lcm_decode.hpp"

namespace d6::rt {

/// Each process's default: udpm on loopback with ttl=0 (nothing leaves the host).
inline constexpr const char *kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

struct BusError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Per-channel receive counters.
struct ChannelStats {
  uint64_t received = 0;   ///< decoded and handed to the handler
  uint64_t malformed = 0;  ///< failed to decode (garbage, truncated, other type)
};

/// Arrival metadata of one message.
struct RxMeta {
  int64_t arrival_ns = 0;  ///< CLOCK_MONOTONIC when the bus delivered it
  std::string channel;
};

class Bus {
 public:
  /// Opens the LCM provider at url (udpm://...). Throws BusError with the cause,
  /// including the loopback multicast route hint when udpm can't start.
  explicit Bus(const std::string &url = kDefaultLcmUrl);
  Bus(const Bus &) = delete;
  Bus &operator=(const Bus &) = delete;

  const std::string &url() const { return url_; }
  /// File descriptor that becomes readable when a message is waiting.
  int fd() { return lcm_.getFileno(); }
  /// Dispatches waiting messages; waits up to timeout_ms for the first one
  /// (0: don't wait). Returns the number of handler calls made, or -1 on error.
  int handle(int timeout_ms);

  template <class T>
  int publish(const std::string &channel, const T &msg) {
    return lcm_.publish(channel, &msg);
  }
  /// Raw bytes (tests use this to inject garbage).
  int publish_raw(const std::string &channel, const void *data, unsigned size) {
    return lcm_.publish(channel, data, size);
  }

  /// Typed subscription: handler(msg, meta) only for messages that decode as T.
  template <class T>
  void subscribe(const std::string &channel, std::function<void(const T &, const RxMeta &)> handler) {
    auto h = std::make_unique<Handler<T>>(this, channel, std::move(handler));
    // The C API directly: lcm-cpp's untyped subscription template trips
    // UBSan's vptr check in the sanitizer build (its callback casts user data
    // to a polymorphic type), so the handler is the callback's user data.
    lcm_subscribe(lcm_.getUnderlyingLCM(), channel.c_str(), &Handler<T>::on_c, h.get());
    handlers_.push_back(std::move(h));
  }

  const ChannelStats &stats(const std::string &channel) { return stats_[channel]; }
  uint64_t malformed_total() const;
  uint64_t received_total() const;

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
  };
  template <class T>
  struct Handler : HandlerBase {
    Handler(Bus *b, std::string ch, std::function<void(const T &, const RxMeta &)> f)
        : bus(b), channel(std::move(ch)), fn(std::move(f)) {}
    static void on_c(const lcm_recv_buf_t *rbuf, const char *chan, void *user) {
      lcm::ReceiveBuffer rb{rbuf->data, rbuf->data_size, rbuf->recv_utime};
      static_cast<Handler *>(user)->on_raw(&rb, std::string(chan));
    }
    void on_raw(const lcm::ReceiveBuffer *rbuf, const std::string &chan) {
      int64_t t = rx_now_ns();
      T msg;
      ChannelStats &st = bus->stats_[chan];
      if (!decode_exact(msg, rbuf->data, rbuf->data_size, scratch)) {
        ++st.malformed;
        return;
      }
      ++st.received;
      ++bus->dispatched_;
      RxMeta meta;
      meta.arrival_ns = t;
      meta.channel = chan;
      fn(msg, meta);
    }
    Bus *bus;
    std::string channel;
    std::function<void(const T &, const RxMeta &)> fn;
    std::vector<uint8_t> scratch;  ///< decode_exact's re-encoding
  };
  static int64_t rx_now_ns();

  std::string url_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, ChannelStats> stats_;
  int dispatched_ = 0;
};

}  // namespace d6::rt
