#ifndef D6_BOARD_H
#define D6_BOARD_H
/// @file board.h
/// The board interface the portable sensor application (app.h) runs on.
/// Implemented by the STM32G431 board support (firmware/bsp/stm32g431/) and
/// by the POSIX port (firmware/posix/, the virtual sensor). The application
/// owns no hardware and no clock: everything physical goes through here.
///
/// d6_board_t is defined by each port; the application only holds a pointer.
/// None of these functions may block longer than stated.

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "can/d6_can.h"
#include "erck/d6_erck.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct d6_board d6_board_t;

/// Monotonic time since the board started, ns.
int64_t d6_board_time_ns(d6_board_t *b);

/// Highest sampling rate this board sustains, Hz (≤ D6CFG_RATE_MAX_HZ):
/// SET_STREAM above it is refused (NACK_RATE), a stored rate above it is
/// lowered to it at boot.
uint32_t d6_board_max_rate_hz(d6_board_t *b);

/// Sets the sampling period of d6_board_wait_tick (1..d6_board_max_rate_hz).
void d6_board_set_rate_hz(d6_board_t *b, uint32_t rate_hz);

/// The rate to boot with, given the stored one: the MCU returns it as is; the
/// POSIX port may override it (--rate).
uint32_t d6_board_boot_rate_hz(d6_board_t *b, uint32_t stored_rate_hz);

/// Blocks until the next sampling tick. Returns the number of ticks missed
/// since the previous call (0 when on time; the schedule then restarts from
/// now), or a negative value when the board asks the application to stop
/// (POSIX: end of input or SIGINT/SIGTERM; the MCU never stops).
int32_t d6_board_wait_tick(d6_board_t *b);

/// Clocks one SPI transaction out of each of the six encoders (command bytes
/// 0xAA 0xFF, then four reply bytes) and returns the replies. bus_flags[i] is
/// D6_ERCK_F_BUS when encoder i's transfer itself failed (timeout), else 0.
void d6_board_read_encoders(d6_board_t *b, uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                            uint8_t bus_flags[D6_ERCK_ENCODERS]);

/// Queues one frame for transmission. false when the transmit queue is full
/// (the frame is dropped; the application counts it) or the bus is off.
bool d6_board_can_send(d6_board_t *b, const d6_can_frame_t *frame);
/// Takes one received frame that passed the board's acceptance filter (the
/// COMMAND id of `node`, set by d6_board_can_filter). false when none.
bool d6_board_can_recv(d6_board_t *b, d6_can_frame_t *frame);
/// Accepts only frames addressed to this node's COMMAND id from now on.
void d6_board_can_filter(d6_board_t *b, uint8_t node);
/// Switches the bus between classic CAN and CAN FD with bit-rate switching.
void d6_board_can_set_fd(d6_board_t *b, bool fd);
/// true if the controller was error-passive or bus-off since the last call.
bool d6_board_can_error_seen(d6_board_t *b);

/// Reads n bytes of the configuration storage (flash page, file). false on
/// a read error (the application then uses defaults and flags it).
bool d6_board_cfg_read(d6_board_t *b, uint8_t *image, size_t n);
/// Erases the configuration storage and writes n bytes (n a multiple of 8).
/// false when erase, program or the read-back check fails.
bool d6_board_cfg_write(d6_board_t *b, const uint8_t *image, size_t n);

/// Reloads the independent watchdog. Must be called at least every 100 ms.
void d6_board_watchdog_kick(d6_board_t *b);
/// true when the last reset was caused by the watchdog.
bool d6_board_reset_by_watchdog(d6_board_t *b);

/// Resets the MCU (does not return there). The POSIX port restarts the
/// application in-process: it returns, and the next d6_board_wait_tick
/// returns D6_BOARD_REBOOT.
void d6_board_reboot(d6_board_t *b);
/// Returned by d6_board_wait_tick after d6_board_reboot on ports that return.
#define D6_BOARD_REBOOT (-2)

#ifdef __cplusplus
}
#endif
#endif /* D6_BOARD_H */
