/// @file semihost.c
/// fil_io.h over ARM semihosting (bkpt 0xAB), for QEMU with
/// `-semihosting-config enable=on,target=native`. No newlib syscalls and no
/// heap: each call is one semihosting operation on a caller-owned buffer.
#include "fil_io.h"

#include <stdint.h>

enum {
  SYS_OPEN = 0x01,
  SYS_CLOSE = 0x02,
  SYS_WRITE0 = 0x04,
  SYS_WRITE = 0x05,
  SYS_READ = 0x06,
  SYS_GET_CMDLINE = 0x15,
  SYS_EXIT = 0x18
};

static int semihost(int op, void *arg) {
  register int r0 __asm__("r0") = op;
  register void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static int str_len(const char *s) {
  int n = 0;
  while (s[n])
    ++n;
  return n;
}

int fil_cmdline(char *buf, int size) {
  uint32_t a[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)size};
  if (semihost(SYS_GET_CMDLINE, a) != 0)
    return -1;
  return (int)a[1];
}

int fil_open(const char *path, int write) {
  uint32_t a[3] = {(uint32_t)(uintptr_t)path, write ? 5u /* "wb" */ : 1u /* "rb" */,
                   (uint32_t)str_len(path)};
  return semihost(SYS_OPEN, a);
}

int fil_read(int fd, void *buf, int n) {
  uint32_t a[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)n};
  int left = semihost(SYS_READ, a); /* bytes NOT read */
  return left < 0 || left > n ? -1 : n - left;
}

int fil_write(int fd, const void *buf, int n) {
  uint32_t a[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)n};
  return semihost(SYS_WRITE, a) == 0 ? 0 : -1;
}

void fil_close(int fd) {
  uint32_t a[1] = {(uint32_t)fd};
  (void)semihost(SYS_CLOSE, a);
}

void fil_puts(const char *s) { (void)semihost(SYS_WRITE0, (void *)(uintptr_t)s); }

/// Called by the startup code with main's return value: QEMU exits with 0 for
/// ADP_Stopped_ApplicationExit and 1 for any other reason.
void fil_exit(int code);
void fil_exit(int code) {
  for (;;)
    (void)semihost(SYS_EXIT, (void *)(uintptr_t)(code == 0 ? 0x20026u : 0x20023u));
}

__attribute__((noinline, used)) void d6_insn_start(void) { __asm__ volatile(""); }
__attribute__((noinline, used)) void d6_insn_stop(void) { __asm__ volatile(""); }
