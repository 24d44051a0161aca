#ifndef D6_CAN_PORT_POSIX_H
#define D6_CAN_PORT_POSIX_H
/// @file can_port_posix.h
/// The virtual sensor's side of a host CAN port (host/can): open by URL,
/// non-blocking send/receive of d6_can_frame_t, a pollable descriptor.

#include <stdbool.h>
#include <stddef.h>

#include "can/d6_can.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct d6v_can d6v_can_t;

/// Opens `udp:...` / `socketcan:...` (host/can URL syntax). NULL and a
/// one-line reason on failure.
d6v_can_t *d6v_can_open(const char *url, char *err, size_t err_len);
/// False (reason in err) when the URL is malformed: a usage error.
bool d6v_can_url_ok(const char *url, char *err, size_t err_len);
void d6v_can_close(d6v_can_t *c);
/// Sends one frame without blocking; false if it could not be sent.
bool d6v_can_send(d6v_can_t *c, const d6_can_frame_t *f);
/// Receives one frame, waiting at most timeout_ms (0: poll); false when none came.
bool d6v_can_recv(d6v_can_t *c, d6_can_frame_t *f, int timeout_ms);
/// true if the port reported an error since the last call.
bool d6v_can_error_seen(d6v_can_t *c);

#ifdef __cplusplus
}
#endif
#endif /* D6_CAN_PORT_POSIX_H */
