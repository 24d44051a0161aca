#pragma once
/// @file port.hpp
/// A CAN port: sends and receives d6_can_frame_t frames on a bus, selected by
/// URI. Two backends:
///   socketcan:IFNAME          a SocketCAN raw socket (CAN and CAN FD)
///   udp:[GROUP][:PORT]        a user-space bus over UDP multicast on loopback
///                             (default udp:239.255.6.6:7606); every frame a
///                             port sends reaches every other port on the same
///                             GROUP:PORT, never itself (see udp_bus.hpp)
/// A port is used by one thread at a time; close() may be called from any
/// thread (receive() then returns Closed within its timeout).
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "can/d6_can.h"

namespace d6::can {

/// Monotonic clock (CLOCK_MONOTONIC), ns.
int64_t monotonic_ns();

/// A received frame, its arrival time and its sender where the bus says.
struct TimedFrame {
  d6_can_frame_t frame{};
  int64_t t_ns = 0;     ///< arrival time (monotonic ns; the kernel's where it records one)
  uint32_t source = 0;  ///< udp: the sending port's id; socketcan: 0 (the bus names no sender)
};

/// Outcome of send() / receive().
enum class IoResult {
  Ok,          ///< done
  Timeout,     ///< receive: nothing within the timeout
  WouldBlock,  ///< send: the socket stayed full for the send timeout; frame dropped
  Closed,      ///< the port was closed
  Error        ///< I/O error (last_error() says which) or invalid frame
};
const char *to_string(IoResult r);

/// Acceptance filter: a frame passes if (id & mask) == (filter.id & mask).
struct Filter {
  uint32_t id = 0;
  uint32_t mask = 0;
};

/// Counters since open.
struct PortStats {
  uint64_t tx_frames = 0;     ///< frames sent
  uint64_t tx_dropped = 0;    ///< send() returned WouldBlock or Error
  uint64_t rx_frames = 0;     ///< frames delivered by receive()
  uint64_t rx_filtered = 0;   ///< frames dropped by the filters (or non-standard frames)
  uint64_t rx_malformed = 0;  ///< datagrams / frames that are not valid CAN frames
  uint64_t rx_own = 0;        ///< udp: own frames looped back and dropped
  uint64_t rx_gaps = 0;       ///< udp: datagrams missing in a sender's sequence
  /// Datagrams / frames the kernel dropped at this port because its receive
  /// buffer was full (SO_RXQ_OVFL): lost before the reader saw them. The
  /// kernel reports the count with the next frame queued after the drops.
  uint64_t rx_overflow = 0;
};

/// Error of open_port() and of the backends' constructors.
class PortError : public std::runtime_error {
 public:
  PortError(const std::string &what, int err, bool bad_uri = false)
      : std::runtime_error(what), errno_(err), bad_uri_(bad_uri) {}
  /// errno of the failing call (0 for a bad URI).
  int error_number() const { return errno_; }
  /// The URI itself is malformed (a usage error: tools exit 2), not the open.
  bool bad_uri() const { return bad_uri_; }

 private:
  int errno_;
  bool bad_uri_;
};

class Port {
 public:
  virtual ~Port() = default;
  /// Sends one frame. Blocks at most the send timeout (10 ms) when the socket is full.
  virtual IoResult send(const d6_can_frame_t &frame) = 0;
  /// Waits up to timeout_ms (< 0: forever, 0: poll) for one frame that passes the
  /// filters. Returns Timeout early when a signal interrupts the wait.
  virtual IoResult receive(TimedFrame &out, int timeout_ms) = 0;
  /// Closes the port; further calls return Closed. Idempotent.
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  /// True if the bus carries CAN FD frames.
  virtual bool fd_capable() const = 0;
  /// Replaces the acceptance filters (empty: accept all).
  virtual void set_filters(const std::vector<Filter> &filters) = 0;
  virtual PortStats stats() const = 0;
  virtual std::string uri() const = 0;
  /// Text of the last Error result.
  virtual std::string last_error() const = 0;
};

/// Opens a port from a URI (see the file comment). Throws PortError with a
/// one-line reason (bad URI — PortError::bad_uri() —, no AF_CAN in this
/// kernel, no such interface, no multicast route, ...).
std::unique_ptr<Port> open_port(const std::string &uri);

/// Checks a URI's syntax without opening anything; throws PortError with
/// bad_uri() set when it is malformed.
void check_uri(const std::string &uri);

/// True if a frame passes a filter list (empty list: true).
bool filters_accept(const std::vector<Filter> &filters, uint32_t id);

}  // namespace d6::can
