/// CAN figures for `make bench`: the bus budget computed from the frame
/// layout with worst-case bit stuffing (d6_can_frame_bits; see
/// common/can/README.md), and the codec's pack/unpack time per sample.
#include <stdio.h>
#include <string.h>

#include "can/d6_can.h"
#include "d6_bench.h"

static void computed(const char *name, double v, const char *unit, const char *how) {
  printf("%s: %.6g %s (computed: %s)\n", name, v, unit, how);
}

static double pct(uint32_t ppm) {
  return (double)ppm / 10000.0;
}

typedef struct {
  d6_can_sample_t s;
  d6_can_frame_t fr[D6_CAN_MAX_FRAMES_PER_SAMPLE];
  d6_can_layout_t layout;
  uint8_t content;
} ctx_t;

static void do_pack(void *p) {
  ctx_t *c = (ctx_t *)p;
  c->s.seq++;
  d6_bench_sink((double)d6_can_pack_sample(3, &c->s, c->content, c->layout, c->fr, 6));
}

static void do_unpack(void *p) {
  ctx_t *c = (ctx_t *)p;
  int32_t acc = 0;
  for (int k = 0; k < 4; ++k) {
    d6_can_msg_t m;
    if (d6_can_unpack(&c->fr[k], &m) == D6_CAN_OK) acc += m.u.vec3.v[0];
  }
  d6_bench_sink((double)acc);
}

int main(void) {
  const uint8_t wp = D6_CAN_CONTENT_DEFAULT;
  const uint32_t hundred = 1000000U, sixty = 600000U;
  computed("can_bus_load_1khz_pct", pct(d6_can_bus_load_ppm(1000, wp, D6_CAN_LAYOUT_CLASSIC)), "%",
           "classic 1 Mbit/s, wrench+pose 4x8-byte frames/sample + heartbeat 20 frames/s, 135 "
           "bit/frame");
  computed("can_max_rate_classic_hz", d6_can_max_rate_hz(wp, D6_CAN_LAYOUT_CLASSIC, hundred), "Hz",
           "wrench+pose, classic, bus load <= 100 %");
  computed("can_max_rate_classic_60pct_hz", d6_can_max_rate_hz(wp, D6_CAN_LAYOUT_CLASSIC, sixty),
           "Hz", "wrench+pose, classic, bus load <= 60 %");
  computed("can_max_rate_classic_wrench_hz",
           d6_can_max_rate_hz(D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC, hundred), "Hz",
           "wrench only, classic, <= 100 %");
  computed("can_max_rate_fd_hz", d6_can_max_rate_hz(wp, D6_CAN_LAYOUT_FD, hundred), "Hz",
           "wrench+pose, one 32-byte FD frame/sample, 1/5 Mbit/s, <= 100 %");
  computed("can_max_rate_fd_60pct_hz", d6_can_max_rate_hz(wp, D6_CAN_LAYOUT_FD, sixty), "Hz",
           "wrench+pose, FD, <= 60 %");
  computed("can_bus_load_fd_4khz_pct", pct(d6_can_bus_load_ppm(4000, wp, D6_CAN_LAYOUT_FD)), "%",
           "wrench+pose at 4 kHz, FD");
  computed("can_bus_load_1khz_two_sensors_wrench_pct",
           2.0 * pct(d6_can_bus_load_ppm(1000, D6_CAN_CONTENT_WRENCH, D6_CAN_LAYOUT_CLASSIC)), "%",
           "leader + follower on one classic bus, wrench only at 1 kHz each");

  ctx_t c;
  memset(&c, 0, sizeof c);
  for (int i = 0; i < 3; ++i) {
    c.s.force[i] = 1234 * (i + 1);
    c.s.moment[i] = -4321 * (i + 1);
    c.s.position[i] = 555 * i;
    c.s.orientation[i] = 40000 * (i - 1);  // one clips
  }
  c.layout = D6_CAN_LAYOUT_CLASSIC;
  c.content = wp;
  const int batch = 1000, repeats = 51;
  d6_bench_report("can_pack_sample_classic_ns", d6_bench_median_ns(do_pack, &c, batch, repeats),
                  "ns", batch, repeats);
  d6_bench_report("can_unpack_sample_classic_ns", d6_bench_median_ns(do_unpack, &c, batch, repeats),
                  "ns", batch, repeats);
  c.layout = D6_CAN_LAYOUT_FD;
  d6_bench_report("can_pack_sample_fd_ns", d6_bench_median_ns(do_pack, &c, batch, repeats), "ns",
                  batch, repeats);
  return 0;
}
