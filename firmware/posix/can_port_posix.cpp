// The virtual sensor's CAN port: the host CAN port library (host/can) behind
// the small C interface the POSIX board uses.
#include "can_port_posix.h"

#include <cstdio>
#include <memory>

#include "can/port.hpp"

struct d6v_can {
  std::unique_ptr<d6::can::Port> port;
  bool error = false;
};

extern "C" {

d6v_can_t *d6v_can_open(const char *url, char *err, size_t err_len) {
  try {
    auto c = std::make_unique<d6v_can>();
    c->port = d6::can::open_port(url);
    return c.release();
  } catch (const std::exception &e) {
    std::snprintf(err, err_len, "CAN port '%s': %s", url, e.what());
    return nullptr;
  }
}

bool d6v_can_url_ok(const char *url, char *err, size_t err_len) {
  try {
    d6::can::check_uri(url);
    return true;
  } catch (const std::exception &e) {
    std::snprintf(err, err_len, "%s", e.what());
    return false;
  }
}

void d6v_can_close(d6v_can_t *c) {
  if (c == nullptr) return;
  c->port->close();
  delete c;
}

bool d6v_can_send(d6v_can_t *c, const d6_can_frame_t *f) {
  const auto r = c->port->send(*f);
  if (r == d6::can::IoResult::Error) c->error = true;
  return r == d6::can::IoResult::Ok;
}

bool d6v_can_recv(d6v_can_t *c, d6_can_frame_t *f, int timeout_ms) {
  d6::can::TimedFrame tf;
  const auto r = c->port->receive(tf, timeout_ms);
  if (r == d6::can::IoResult::Error) c->error = true;
  if (r != d6::can::IoResult::Ok) return false;
  *f = tf.frame;
  return true;
}

bool d6v_can_error_seen(d6v_can_t *c) {
  const bool e = c->error;
  c->error = false;
  return e;
}

}  // extern "C"
