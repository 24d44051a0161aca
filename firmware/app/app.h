#ifndef D6_APP_H
#define D6_APP_H
/// @file app.h
/// The Delta6 sensor application, portable C99: the same code runs on the
/// STM32G431 and in the POSIX virtual sensor. Each sampling tick:
///   read six ERCK-05 frames → decode (common/erck) → fixed-point pipeline
///   (common/d6fix: counts → FK pose → spring torques → TCP wrench) → tare →
///   wire values → CAN frames (common/can codec) → transmit;
/// then commands are answered (ACK/NACK) and every 100 ms the heartbeat
/// (STATUS + INFO) goes out.
///
/// The core is pure: d6_app_init, d6_app_update, d6_app_command and
/// d6_app_heartbeat touch nothing but their arguments, so unit tests and the
/// instruction-count harness drive them without a board. d6_app_step and
/// d6_app_run are the glue to board.h.
///
/// A sample with any faulty encoder is invalid: it produces no pose and no
/// wrench; its frames carry D6_CAN_ST_ENC_FAULT and the last valid values
/// (held), and its sequence number, so the receiver sees the fault in order.

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "can/d6_can.h"
#include "d6cfg/d6cfg.h"
#include "d6fix/d6fix.h"
#include "erck/d6_erck.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Firmware version sent in the INFO frame.
#define D6_APP_FW_MAJOR 0u
#define D6_APP_FW_MINOR 1u
#define D6_APP_FW_PATCH 0u
/// Heartbeat period, ns.
#define D6_APP_HEARTBEAT_NS ((int64_t)D6_CAN_HEARTBEAT_PERIOD_MS * 1000000)
/// Highest stream rate the application accepts on any board, Hz; each board
/// may allow less (d6_board_max_rate_hz → d6_app_t::max_rate_hz).
#define D6_APP_RATE_MAX_HZ D6CFG_RATE_MAX_HZ
/// Largest bus load a SET_STREAM may ask for, ppm (80 %).
#define D6_APP_BUS_LOAD_MAX_PPM 800000u
/// Frames one tick can produce: a sample's frames, ACK, STATUS, INFO.
#define D6_APP_MAX_FRAMES_PER_TICK (D6_CAN_MAX_FRAMES_PER_SAMPLE + 3u)

/// Effects of a command that the board must carry out (d6_app_reply_t).
enum {
  D6_APP_FX_STORE = 1u << 0,  ///< write app->image (D6CFG_IMAGE_BYTES) to config storage
  D6_APP_FX_RATE = 1u << 1,   ///< set the tick rate to app->rate_hz
  D6_APP_FX_BUS = 1u << 2,    ///< switch the bus format to app->layout
  D6_APP_FX_REBOOT = 1u << 3  ///< reset after the ACK is sent
};

typedef struct {
  /* configuration */
  d6cfg_t cfg;                       ///< active persistent configuration
  d6cfg_status_t cfg_status;         ///< result of loading it at boot (defaults unless OK)
  uint32_t cfg_crc;                  ///< d6cfg_record_crc of the active record (INFO, QUERY ACK)
  uint8_t image[D6CFG_IMAGE_BYTES];  ///< image to store (D6_APP_FX_STORE)
  d6cfg_t cfg_before_store;          ///< restored when the store fails
  uint8_t stored_node_id;     ///< node id of the stored record (SET_NODE_ID: used after reboot)
  uint8_t node_before_store;  ///< restored when the store fails
  d6fix_params_t fix;         ///< pipeline parameters derived from cfg
  bool watchdog_reset;        ///< the last reset was the watchdog's
  /* encoders and pipeline */
  d6_erck_bank_t enc;          ///< per-encoder fault flags and counters
  d6_erck_sample_t sample;     ///< latest decoded sample
  d6fix_status_t fix_status;   ///< pipeline status of the latest valid sample
  d6fix_state_t state;         ///< latest pipeline state, wrench tared (valid iff have_state)
  d6q_n_t untared_force[3];    ///< the state's force before the tare (TARE takes it)
  d6q_nm_t untared_moment[3];  ///< the state's moment before the tare
  bool have_state;             ///< latest sample was valid and the pipeline succeeded
  d6fix_wire_t wire;           ///< last good wire values (held while faulty)
  /* stream */
  bool streaming;
  uint8_t content;  ///< D6_CAN_CONTENT_* bits
  d6_can_layout_t layout;
  uint16_t rate_hz;
  uint16_t max_rate_hz;  ///< highest rate this board samples at (init: D6_APP_RATE_MAX_HZ)
  uint32_t seq;  ///< sequence number of the next streamed sample
  /* tare (bias, TCP frame, pipeline formats) */
  bool tared;
  d6q_n_t bias_force[3];
  d6q_nm_t bias_moment[3];
  /* faults and counters */
  uint16_t latched;           ///< D6_CAN_FAULT_* latched until the next STATUS
  uint32_t samples;           ///< ticks processed
  uint32_t kin_faults;        ///< samples whose pipeline failed
  uint32_t tx_dropped;        ///< frames the board could not queue
  uint32_t deadline_misses;   ///< ticks missed
  uint32_t bad_commands;      ///< commands answered with a NACK
  int64_t boot_ns;            ///< board time at init
  int64_t next_heartbeat_ns;  ///< board time of the next STATUS + INFO
} d6_app_t;

/// What the caller must do after d6_app_command: carry out `effects` (in the
/// order STORE, then send the ACK, then RATE/BUS/REBOOT), then send `ack`
/// and, if `status_info`, one STATUS and one INFO frame.
typedef struct {
  uint8_t effects;   ///< D6_APP_FX_*
  bool respond;      ///< false: the frame was not for us, nothing to send
  bool status_info;  ///< QUERY: STATUS and INFO follow the ACK
  d6_can_ack_t ack;
} d6_app_reply_t;

/// Initialises the application from the configuration storage image (NULL
/// or a failed read: defaults, CONFIG_DEFAULT fault), at board time now_ns.
/// Streaming starts with the stored rate/content/layout.
void d6_app_init(d6_app_t *app, const uint8_t *cfg_image_or_null, size_t n, bool watchdog_reset,
                 int64_t now_ns);

/// One sample: decodes the six replies (bus_flags as from the board, may be
/// NULL), runs the pipeline, applies the tare, and, when streaming, packs the
/// sample's frames into out (max_frames ≥ D6_CAN_MAX_FRAMES_PER_SAMPLE).
/// Returns the number of frames written (0 when not streaming).
size_t d6_app_update(d6_app_t *app, const uint8_t frames[D6_ERCK_ENCODERS][D6_ERCK_FRAME_BYTES],
                     const uint8_t *bus_flags_or_null, d6_can_frame_t *out, size_t max_frames);

/// Handles one received frame (COMMAND for our node; anything else is
/// ignored: reply->respond false). Changes app state and fills reply.
void d6_app_command(d6_app_t *app, const d6_can_frame_t *frame, d6_app_reply_t *reply);
/// Highest stream rate SET_STREAM accepts for content and layout: the
/// board's sampling limit (max_rate_hz) or the bus load limit
/// (D6_APP_BUS_LOAD_MAX_PPM), whichever is lower; 0 for bad content/layout.
uint32_t d6_app_max_rate_hz(const d6_app_t *app, uint8_t content, d6_can_layout_t layout);
/// Call when D6_APP_FX_STORE failed: restores the previous configuration and
/// turns the ACK into D6_CAN_NACK_STORAGE.
void d6_app_store_failed(d6_app_t *app, d6_app_reply_t *reply);

/// Packs the STATUS and INFO frames (out[0], out[1]) for board time now_ns
/// and clears the latched faults. Returns 2.
size_t d6_app_status_info(d6_app_t *app, int64_t now_ns, d6_can_frame_t out[2]);
/// The heartbeat: when now_ns has reached the next heartbeat time, packs
/// STATUS + INFO as d6_app_status_info and returns 2; else returns 0.
size_t d6_app_heartbeat(d6_app_t *app, int64_t now_ns, d6_can_frame_t out[2]);
/// STATUS fault flags (D6_CAN_FAULT_*) now, including the latched ones.
uint16_t d6_app_faults(const d6_app_t *app);

/* ---- glue to board.h ---- */
struct d6_board;
/// One tick's work on a board: read encoders, update, transmit, answer
/// commands, heartbeat, kick the watchdog. missed_ticks as from
/// d6_board_wait_tick (≥ 0).
void d6_app_step(d6_app_t *app, struct d6_board *b, int32_t missed_ticks);
/// Boots (reads the config storage) and runs until d6_board_wait_tick asks
/// to stop; returns then. A reboot request restarts from boot on ports whose
/// d6_board_reboot returns.
void d6_app_run(d6_app_t *app, struct d6_board *b);

#ifdef __cplusplus
}
#endif
#endif /* D6_APP_H */
