/* delta6-cfg: writes or prints the sensor's configuration record (the 40-byte
 * image of common/d6cfg that lives in the MCU's last flash page and in
 * delta6-virtual's --flash file). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "d6cfg/d6cfg.h"

static void usage(FILE *f) {
  fputs(
      "usage: delta6-cfg --print FILE\n"
      "       delta6-cfg --out FILE [--from FILE] [settings]\n"
      "Prints or writes the Delta6 sensor configuration record (zero offsets, direction\n"
      "signs, spring variant, stream settings; version + CRC-32). The file is what\n"
      "delta6-virtual --flash uses; on the MCU: st-flash write FILE 0x0801F800.\n"
      "\n"
      "  --print FILE      decode FILE and print it (exit 1 if it does not load)\n"
      "  --out FILE        write a record (defaults, or --from FILE, plus settings)\n"
      "  --from FILE       start from this record instead of the defaults\n"
      "  --zero a,b,c,d,e,f  zero offsets (raw counts 0..16383 at the neutral pose)\n"
      "  --signs s1,...,s6 direction signs, each +1 or -1 (default +1,+1,+1,-1,-1,-1)\n"
      "  --variant NAME    original | double-springs-roll-pitch\n"
      "  --rate HZ         stream rate at boot (1..5000; the STM32 board samples at most 2000)\n"
      "  --content C       wrench | pose | raw | wrench+pose | all\n"
      "  --fd / --classic  CAN FD (BRS) or classic frames at boot\n"
      "  --node N          CAN node id 0..15\n"
      "  --help            this text\n",
      f);
}

static int fail(const char *msg, const char *arg) {
  fprintf(stderr, "delta6-cfg: %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
  return 2;
}

/* Reads a whole record image; a directory, a short (truncated) file or a
 * read error is said as such (not as "erased" or "CRC mismatch"). */
static int read_image(const char *path, uint8_t img[D6CFG_IMAGE_BYTES]) {
  struct stat sb;
  if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode)) {
    fprintf(stderr, "delta6-cfg: %s: is a directory, not a record file\n", path);
    return -1;
  }
  FILE *f = fopen(path, "rb");
  if (f == NULL) {
    fprintf(stderr, "delta6-cfg: %s: %s\n", path, strerror(errno));
    return -1;
  }
  memset(img, 0xFF, D6CFG_IMAGE_BYTES);
  const size_t n = fread(img, 1, D6CFG_IMAGE_BYTES, f);
  const int err = ferror(f) ? errno : 0;
  fclose(f);
  if (err != 0) {
    fprintf(stderr, "delta6-cfg: %s: %s\n", path, strerror(err));
    return -1;
  }
  if (n < D6CFG_IMAGE_BYTES) {
    fprintf(stderr, "delta6-cfg: %s: truncated: %zu of %u bytes\n", path, n, (unsigned)D6CFG_IMAGE_BYTES);
    return -1;
  }
  return 0;
}

/* Writes the image to path through a temporary file in the same folder,
 * renamed over it: a failed or interrupted write leaves the old file. */
static int write_image(const char *path, const uint8_t img[D6CFG_IMAGE_BYTES]) {
  char tmp[4096];
  const size_t n = strlen(path);
  if (n + sizeof ".tmp-XXXXXX" > sizeof tmp) {
    fprintf(stderr, "delta6-cfg: %s: path too long\n", path);
    return -1;
  }
  memcpy(tmp, path, n);
  memcpy(tmp + n, ".tmp-XXXXXX", sizeof ".tmp-XXXXXX");
  const int fd = mkstemp(tmp);
  if (fd < 0) {
    fprintf(stderr, "delta6-cfg: %s: cannot create a temporary file next to it: %s\n", path, strerror(errno));
    return -1;
  }
  int ok = write(fd, img, D6CFG_IMAGE_BYTES) == (ssize_t)D6CFG_IMAGE_BYTES && fsync(fd) == 0;
  int err = ok ? 0 : errno;
  if (close(fd) != 0 && ok) {
    ok = 0;
    err = errno;
  }
  if (ok && rename(tmp, path) != 0) {
    ok = 0;
    err = errno;
  }
  if (!ok) {
    fprintf(stderr, "delta6-cfg: %s: %s\n", path, strerror(err));
    (void)unlink(tmp);
  }
  return ok ? 0 : -1;
}

/* Six comma-separated integers in [lo, hi]. */
static int parse6(const char *s, long lo, long hi, long out[6]) {
  for (int i = 0; i < 6; ++i) {
    char *end = NULL;
    errno = 0;
    out[i] = strtol(s, &end, 10);
    if (errno != 0 || end == s || out[i] < lo || out[i] > hi) return -1;
    if (i < 5) {
      if (*end != ',') return -1;
      s = end + 1;
    } else if (*end != '\0') {
      return -1;
    }
  }
  return 0;
}

static long parse_long(const char *s, long lo, long hi, int *ok) {
  char *end = NULL;
  errno = 0;
  const long v = strtol(s, &end, 10);
  *ok = errno == 0 && end != s && *end == '\0' && v >= lo && v <= hi;
  return v;
}

static void print_cfg(const d6cfg_t *c, uint32_t crc) {
  static const char *const variants[2] = {"original", "double-springs-roll-pitch"};
  printf("version: %u\nconfig_crc: 0x%08lx (INFO, QUERY detail)\nzeroed: %s\nzero_counts:",
         (unsigned)D6CFG_VERSION, (unsigned long)crc, c->zeroed ? "yes" : "no");
  for (int i = 0; i < D6CFG_JOINTS; ++i) printf(" %u", (unsigned)c->zero_counts[i]);
  printf("\njoint_sign:");
  for (int i = 0; i < D6CFG_JOINTS; ++i) printf(" %+d", c->joint_sign[i]);
  printf("\nvariant: %s\nrate_hz: %u\ncontent:%s%s%s\nlayout: %s\nnode_id: %u\n",
         variants[c->variant & 1u], (unsigned)c->rate_hz,
         (c->stream_mask & D6CFG_STREAM_WRENCH) ? " wrench" : "",
         (c->stream_mask & D6CFG_STREAM_POSE) ? " pose" : "",
         (c->stream_mask & D6CFG_STREAM_RAW) ? " raw" : "", c->can_fd ? "fd" : "classic",
         (unsigned)c->node_id);
}

/* The files named on the command line. */
typedef struct {
  const char *print, *out, *from;
} files_t;

/* First pass: checks every option and finds the files. Returns -1 to go on,
 * else the exit status (0 after --help, 2 on a usage error). */
static int scan_options(int argc, char **argv, files_t *fl) {
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    }
    if (strcmp(a, "--fd") == 0 || strcmp(a, "--classic") == 0) continue;
    if (i + 1 >= argc) return fail("option needs a value (see --help)", a);
    const char *v = argv[++i];
    if (strcmp(a, "--print") == 0) {
      fl->print = v;
    } else if (strcmp(a, "--out") == 0) {
      fl->out = v;
    } else if (strcmp(a, "--from") == 0) {
      fl->from = v;
    } else if (strcmp(a, "--zero") != 0 && strcmp(a, "--signs") != 0 &&
               strcmp(a, "--variant") != 0 && strcmp(a, "--rate") != 0 &&
               strcmp(a, "--content") != 0 && strcmp(a, "--node") != 0) {
      return fail("unknown option (see --help)", a);
    }
  }
  if (fl->print != NULL && fl->out != NULL)
    return fail("--print and --out exclude each other (see --help)", NULL);
  if (fl->print != NULL && fl->from != NULL)
    return fail("--from goes with --out, not --print (see --help)", NULL);
  if (fl->print == NULL && fl->out == NULL)
    return fail("--out FILE or --print FILE is required (see --help)", NULL);
  return -1;
}

/* --print FILE: 0 printed, 1 the file does not load. */
static int print_file(const char *path) {
  uint8_t img[D6CFG_IMAGE_BYTES];
  d6cfg_t c;
  d6cfg_default(&c);
  if (read_image(path, img) != 0) return 1;
  const d6cfg_status_t st = d6cfg_decode(img, sizeof img, &c);
  if (st != D6CFG_OK) {
    fprintf(stderr, "delta6-cfg: %s: %s (the sensor would boot with defaults)\n", path, d6cfg_status_str(st));
    return 1;
  }
  print_cfg(&c, d6cfg_record_crc(&c));
  return 0;
}

/* --from FILE: the record to start from; 0 loaded, 1 it does not load. */
static int load_from(const char *path, d6cfg_t *c) {
  uint8_t img[D6CFG_IMAGE_BYTES];
  if (read_image(path, img) != 0) return 1;
  const d6cfg_status_t st = d6cfg_decode(img, sizeof img, c);
  if (st != D6CFG_OK) {
    fprintf(stderr, "delta6-cfg: %s: %s\n", path, d6cfg_status_str(st));
    return 1;
  }
  return 0;
}

/* --content's names: the stream mask, or 0 for an unknown name. */
static uint8_t content_mask(const char *v) {
  if (strcmp(v, "all") == 0) return D6CFG_STREAM_WRENCH | D6CFG_STREAM_POSE | D6CFG_STREAM_RAW;
  if (strcmp(v, "wrench+pose") == 0) return D6CFG_STREAM_WRENCH | D6CFG_STREAM_POSE;
  if (strcmp(v, "wrench") == 0) return D6CFG_STREAM_WRENCH;
  if (strcmp(v, "pose") == 0) return D6CFG_STREAM_POSE;
  if (strcmp(v, "raw") == 0) return D6CFG_STREAM_RAW;
  return 0;
}

/* One setting with its value (a, v) applied to c: 0, or 2 with the message.
 * Options that are not settings (--out, --from) are left alone. */
static int apply_setting(const char *a, const char *v, d6cfg_t *c) {
  long six[6];
  int ok = 1;
  if (strcmp(a, "--zero") == 0) {
    if (parse6(v, 0, 16383, six) != 0) return fail("--zero: six counts 0..16383, comma-separated", v);
    for (int k = 0; k < 6; ++k) c->zero_counts[k] = (uint16_t)six[k];
    c->zeroed = 1;
  } else if (strcmp(a, "--signs") == 0) {
    if (parse6(v, -1, 1, six) != 0) return fail("--signs: six of +1/-1, comma-separated", v);
    for (int k = 0; k < 6; ++k) {
      if (six[k] == 0) return fail("--signs: a sign is +1 or -1", v);
      c->joint_sign[k] = (int8_t)six[k];
    }
  } else if (strcmp(a, "--variant") == 0) {
    if (strcmp(v, "original") == 0)
      c->variant = 0;
    else if (strcmp(v, "double-springs-roll-pitch") == 0)
      c->variant = 1;
    else
      return fail("--variant: original or double-springs-roll-pitch", v);
  } else if (strcmp(a, "--rate") == 0) {
    c->rate_hz = (uint16_t)parse_long(v, D6CFG_RATE_MIN_HZ, D6CFG_RATE_MAX_HZ, &ok);
    if (!ok) return fail("--rate: 1..5000", v);
  } else if (strcmp(a, "--node") == 0) {
    c->node_id = (uint8_t)parse_long(v, 0, 15, &ok);
    if (!ok) return fail("--node: 0..15", v);
  } else if (strcmp(a, "--content") == 0) {
    const uint8_t m = content_mask(v);
    if (m == 0) return fail("--content: wrench, pose, raw, wrench+pose or all", v);
    c->stream_mask = m;
  }
  return 0;
}

/* Second pass: the settings in command-line order (scan_options checked
 * that each option has its value). 0, or 2 for a bad value. */
static int apply_settings(int argc, char **argv, d6cfg_t *c) {
  for (int i = 1; i < argc; ++i) {
    const char *a = argv[i];
    if (strcmp(a, "--fd") == 0) {
      c->can_fd = 1;
      continue;
    }
    if (strcmp(a, "--classic") == 0) {
      c->can_fd = 0;
      continue;
    }
    const int rc = apply_setting(a, argv[++i], c);
    if (rc != 0) return rc;
  }
  return 0;
}

/* --out FILE: encodes c, writes it and prints it; 0, or 1 on failure. */
static int write_record(const char *path, const d6cfg_t *c) {
  uint8_t img[D6CFG_IMAGE_BYTES];
  const d6cfg_status_t st = d6cfg_encode(c, img, sizeof img);
  if (st != D6CFG_OK) {
    fprintf(stderr, "delta6-cfg: %s\n", d6cfg_status_str(st));
    return 1;
  }
  if (write_image(path, img) != 0) return 1;
  print_cfg(c, d6cfg_record_crc(c));
  return 0;
}

int main(int argc, char **argv) {
  files_t fl = {NULL, NULL, NULL};
  const int rc = scan_options(argc, argv, &fl);
  if (rc >= 0) return rc;
  if (fl.print != NULL) return print_file(fl.print);
  d6cfg_t c;
  d6cfg_default(&c);
  if (fl.from != NULL && load_from(fl.from, &c) != 0) return 1;
  const int bad = apply_settings(argc, argv, &c);
  if (bad != 0) return bad;
  return write_record(fl.out, &c);
}
