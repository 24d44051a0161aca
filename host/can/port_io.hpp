#pragma once
/// @file port_io.hpp
/// Internal to the port backends (socketcan.cpp, udp_bus.cpp): the waits of
/// a non-blocking socket, written once. Not part of the port API.
#include <sys/socket.h>

#include <cstdint>
#include <string>

#include "can/port.hpp"

namespace d6::can::detail {

/// "what: strerror(err)".
std::string errno_text(const std::string &what, int err);

/// True if a send that failed with errno `err` may succeed later (the socket
/// or the device queue is full: EAGAIN, EWOULDBLOCK, ENOBUFS).
bool send_would_block(int err);

/// After such a send: waits for `fd` to become writable, at most until
/// deadline_ns (monotonic). False when the deadline has passed (the caller
/// drops the frame and returns WouldBlock).
bool wait_writable(int fd, int64_t deadline_ns);

/// After a non-blocking receive call `call` (e.g. "udp bus: recv") failed
/// with errno `err`: EINTR → Ok at once; EAGAIN/EWOULDBLOCK (nothing there)
/// → waits until `fd` or `wake_fd` (the eventfd close() writes) is readable
/// or deadline_ns passes (< 0: no deadline); any other errno → Error.
/// Ok: try the receive again; Timeout: the deadline passed, or a signal
/// interrupted the wait (callers look at their signal flags); Error: `error`
/// says why.
IoResult wait_readable(int err, const char *call, int fd, int wake_fd, int64_t deadline_ns,
                       std::string &error);

/// Asks the kernel to attach, to every received datagram or frame, its
/// arrival time (SO_TIMESTAMPNS) and the socket's count of datagrams dropped
/// for a full receive buffer (SO_RXQ_OVFL). False (errno set) if refused.
bool enable_rx_meta(int fd);

/// Control buffer for recvmsg() large enough for both.
struct RxControl {
  alignas(cmsghdr) char buf[128];
};

/// What the kernel attached to one recvmsg() (see enable_rx_meta).
struct RxMeta {
  /// Arrival time on the monotonic clock: the kernel's receive time, so a
  /// reader that was paused still sees when each frame arrived; `mono_now`
  /// when the kernel gave none (or an implausible one).
  int64_t t_ns = 0;
  bool have_drops = false;  ///< SO_RXQ_OVFL present
  uint32_t drops = 0;       ///< datagrams the kernel dropped since the socket opened
};
/// Reads the metadata of `msg` (after recvmsg); mono_now = monotonic_ns() taken after it.
RxMeta rx_meta(msghdr &msg, int64_t mono_now);
/// The same with the CLOCK_REALTIME read (ns) that goes with mono_now, for
/// several messages of one recvmmsg(): each keeps its own age against the
/// same pair of clock reads, so their order is kept however long the caller
/// takes between them.
RxMeta rx_meta(msghdr &msg, int64_t mono_now, int64_t real_now);
/// CLOCK_REALTIME in ns.
int64_t realtime_ns();

}  // namespace d6::can::detail
