/// @file insn_count.c
/// QEMU TCG plugin (QEMU 7.2, plugin API v1): counts guest instructions
/// executed between two code addresses, for instruction-count figures of
/// bare-metal images. Debian ships no qemu-plugin.h, so the few API entry
/// points used are declared below, exactly as QEMU 7.2 defines them.
///
/// Arguments (-plugin libd6_insn_count.so,start=ADDR,stop=ADDR[,out=FILE]):
///   start, stop  addresses (hex with 0x, or decimal; the Thumb bit is
///                ignored) of the first instruction of the start and the stop
///                marker (e.g. functions d6_insn_start, d6_insn_stop);
///   out          file for the results (default: QEMU's log, -d plugin -D F).
/// Every instruction adds one to a counter (an inline op, cheap). Entering
/// `start` records the counter; entering `stop` writes the difference since
/// the last `start` as one line "N" (regions in execution order). The count
/// therefore includes the start marker's own instructions and the call into
/// the stop marker: measure an empty region and subtract it.
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- QEMU 7.2 plugin API (include/qemu/qemu-plugin.h), the parts used ---- */
#define QEMU_PLUGIN_EXPORT __attribute__((visibility("default")))
#define QEMU_PLUGIN_VERSION 1
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t; /* only passed through */
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *insn,
                                            qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op, void *ptr, uint64_t imm);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
void qemu_plugin_outs(const char *string);
/* ------------------------------------------------------------------------- */

QEMU_PLUGIN_EXPORT int qemu_plugin_version = QEMU_PLUGIN_VERSION;
QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv);

/* Plugin state: one instance per QEMU process, single vCPU images. */
static uint64_t insn_counter;
static uint64_t start_snapshot;
static int armed;
static uint64_t start_addr, stop_addr;
static FILE *out_file;
static uint64_t regions;

static void on_start(unsigned int vcpu, void *udata) {
  (void)vcpu;
  (void)udata;
  start_snapshot = insn_counter;
  armed = 1;
}

static void on_stop(unsigned int vcpu, void *udata) {
  (void)vcpu;
  (void)udata;
  if (!armed)
    return;
  armed = 0;
  ++regions;
  char line[32];
  snprintf(line, sizeof line, "%" PRIu64 "\n", insn_counter - start_snapshot);
  if (out_file)
    fputs(line, out_file);
  else
    qemu_plugin_outs(line);
}

static void on_tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
  (void)id;
  size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn *insn = qemu_plugin_tb_get_insn(tb, i);
    uint64_t va = qemu_plugin_insn_vaddr(insn);
    /* the marker callbacks are registered before the count, on both markers
     * alike, so the difference counts each instruction once */
    if (va == start_addr)
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_start, QEMU_PLUGIN_CB_NO_REGS, NULL);
    if (va == stop_addr)
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_stop, QEMU_PLUGIN_CB_NO_REGS, NULL);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &insn_counter, 1);
  }
}

static void on_exit_cb(qemu_plugin_id_t id, void *udata) {
  (void)id;
  (void)udata;
  if (out_file) {
    fclose(out_file);
    out_file = NULL;
  }
}

static int parse_addr(const char *s, uint64_t *v) {
  char *end = NULL;
  unsigned long long x = strtoull(s, &end, 0);
  if (end == s || *end != '\0')
    return 0;
  *v = (uint64_t)x & ~(uint64_t)1; /* Thumb bit */
  return 1;
}

QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv) {
  (void)info;
  int have_start = 0, have_stop = 0;
  for (int i = 0; i < argc; ++i) {
    const char *a = argv[i];
    if (strncmp(a, "start=", 6) == 0)
      have_start = parse_addr(a + 6, &start_addr);
    else if (strncmp(a, "stop=", 5) == 0)
      have_stop = parse_addr(a + 5, &stop_addr);
    else if (strncmp(a, "out=", 4) == 0) {
      out_file = fopen(a + 4, "w");
      if (!out_file) {
        fprintf(stderr, "insn_count: cannot open %s\n", a + 4);
        return -1;
      }
    } else {
      fprintf(stderr, "insn_count: unknown argument %s\n", a);
      return -1;
    }
  }
  if (!have_start || !have_stop) {
    fprintf(stderr, "insn_count: need start=ADDR and stop=ADDR\n");
    return -1;
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_trans);
  qemu_plugin_register_atexit_cb(id, on_exit_cb, NULL);
  return 0;
}
