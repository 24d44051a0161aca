#pragma once
/// @file bus.hpp
/// The intra-host LCM bus of one process: typed publish, and typed
/// subscriptions that decode themselves so that a garbage, truncated or
/// wrongly typed message (LCM's fingerprint), or one that is not its type's
/// own encoding (decode_exact, lcm_decode.hpp), is dropped and counted per
/// channel instead of reaching a handler.
///
/// Lanes. Every socket on a udpm port receives every datagram sent to it, so
/// on one port each message wakes every process of the bus (and its LCM
/// receive thread). The high-rate channels therefore each travel on a port of
/// their own, the URL's port + lane_of(channel), and a message wakes only the
/// processes that subscribe to it (and the recorders, one per lane). A Bus
/// opens one lcm::LCM per lane it uses. Other providers (memq://, file://)
/// have one lane.
#include <lcm/lcm-cpp.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/lcm_decode.hpp"

namespace d6::rt {

/// Each process's default: udpm on loopback with ttl=0 (nothing leaves the host).
inline constexpr const char *kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";

/// Number of lanes: 0 for the low-rate channels (health, requests, teleop,
/// relay, ...), 1-4 for the leader side's high-rate channels, 5-8 for the
/// follower side's (a prefix that starts with 'F', as "F." of the launch files).
inline constexpr int kLanes = 9;

/// Messages that may wait per subscription before LCM drops (its default: 30).
inline constexpr int kQueueCapacity = 4096;

/// The lane of a channel: by its name after the prefix (the part after the
/// last '.'): DELTA6_SAMPLE 1, SIM_TRUTH 2, ARM_STATE and GRIPPER_STATE 3,
/// ARM_COMMAND and GRIPPER_COMMAND 4 (+4 on the follower side); else 0.
int lane_of(std::string_view channel);

/// Whether url has lanes: a udpm URL without the option lanes=off (which
/// puts every channel on the URL's own port, as plain LCM tools expect, at
/// the cost of waking every process for every message). Throws BusError for
/// a lanes= value other than on or off.
bool lanes_enabled(const std::string &url);

/// The URL of a lane: udpm with lanes, the port + lane; otherwise url itself.
/// The lanes= option is taken out (it is ours, not LCM's). Throws BusError
/// for a udpm URL without a valid port.
std::string lane_url(const std::string &url, int lane);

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
  /// CLOCK_MONOTONIC when it arrived: the kernel's receive stamp of the
  /// datagram (LCM's recv_utime, CLOCK_REALTIME in µs, carried over to the
  /// monotonic clock), so a process that drains its bus once per loop period
  /// still sees when each message came; the dispatch time when the stamp is
  /// missing or not plausible (after now, or over 1 s before it).
  int64_t arrival_ns = 0;
  std::string channel;
};

class Bus {
 public:
  /// Opens the LCM provider at url (udpm://...), lane 0. Throws BusError with
  /// the cause, including the loopback multicast route hint when udpm can't
  /// start.
  explicit Bus(const std::string &url = kDefaultLcmUrl);
  ~Bus();
  Bus(const Bus &) = delete;
  Bus &operator=(const Bus &) = delete;

  const std::string &url() const { return url_; }
  /// File descriptor that becomes readable when a message is waiting on any
  /// lane this bus subscribes to (an epoll descriptor).
  int fd() const { return epoll_fd_; }
  /// Dispatches waiting messages; waits up to timeout_ms for the first one
  /// (0: don't wait). Returns the number of handler calls made, or -1 on error.
  int handle(int timeout_ms);

  template <class T>
  int publish(const std::string &channel, const T &msg) {
    return lane(channel).publish(channel, &msg);
  }
  /// Raw bytes (tests use this to inject garbage).
  int publish_raw(const std::string &channel, const void *data, unsigned size) {
    return lane(channel).publish(channel, data, size);
  }

  /// Typed subscription: handler(msg, meta) only for messages that decode as T.
  template <class T>
  void subscribe(const std::string &channel, std::function<void(const T &, const RxMeta &)> handler) {
    auto h = std::make_unique<Handler<T>>(this, channel, std::move(handler));
    // The C API directly: lcm-cpp's untyped subscription template trips
    // UBSan's vptr check in the sanitizer build (its callback casts user data
    // to a polymorphic type), so the handler is the callback's user data.
    lcm::LCM &l = lane(channel);
    // LCM keeps 30 messages per subscription by default and drops beyond; a
    // process that drains its bus once per loop period (the nodes) or
    // stalls for a while must not lose them, so more may wait.
    lcm_subscription_set_queue_capacity(lcm_subscribe(l.getUnderlyingLCM(), channel.c_str(), &Handler<T>::on_c, h.get()),
                                        kQueueCapacity);
    watch(l);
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
      const int64_t t = arrival_ns(rbuf->recv_utime);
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
  /// RxMeta::arrival_ns from LCM's recv_utime.
  static int64_t arrival_ns(int64_t recv_utime);
  /// The lcm::LCM of channel's lane, opened on first use (throws BusError).
  lcm::LCM &lane(const std::string &channel);
  /// Adds a lane's receive descriptor to the epoll set (once).
  void watch(lcm::LCM &l);

  std::string url_;
  bool udpm_ = false;  ///< lanes apply (else everything is lane 0, on url_ without lanes=)
  std::array<std::unique_ptr<lcm::LCM>, kLanes> lanes_;
  std::array<bool, kLanes> watched_{};
  int epoll_fd_ = -1;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, ChannelStats> stats_;
  int dispatched_ = 0;
};

}  // namespace d6::rt
