/// @file host_io.c
/// fil_io.h over stdio, for the host build of the FIL harness.
#include "fil_io.h"

#include <stdio.h>
#include <string.h>

#define FIL_MAX_FILES 8
static FILE *fil_files[FIL_MAX_FILES]; /* host harness only (not library code) */
static int fil_argc;
static char **fil_argv;

int main(int argc, char **argv) {
  fil_argc = argc;
  fil_argv = argv;
  return fil_run();
}

int fil_cmdline(char *buf, int size) {
  int n = 0;
  for (int i = 0; i < fil_argc; ++i) {
    int l = (int)strlen(fil_argv[i]);
    if (n + l + 2 > size)
      return -1;
    if (i)
      buf[n++] = ' ';
    memcpy(buf + n, fil_argv[i], (size_t)l);
    n += l;
  }
  buf[n] = '\0';
  return n;
}

int fil_open(const char *path, int write) {
  for (int i = 0; i < FIL_MAX_FILES; ++i) {
    if (!fil_files[i]) {
      fil_files[i] = fopen(path, write ? "wb" : "rb");
      return fil_files[i] ? i : -1;
    }
  }
  return -1;
}

int fil_read(int fd, void *buf, int n) {
  size_t r = fread(buf, 1, (size_t)n, fil_files[fd]);
  return ferror(fil_files[fd]) ? -1 : (int)r;
}

int fil_write(int fd, const void *buf, int n) {
  return fwrite(buf, 1, (size_t)n, fil_files[fd]) == (size_t)n ? 0 : -1;
}

void fil_close(int fd) {
  fclose(fil_files[fd]);
  fil_files[fd] = NULL;
}

void fil_puts(const char *s) { fputs(s, stderr); }

void d6_insn_start(void) {}
void d6_insn_stop(void) {}
