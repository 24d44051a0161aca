#ifndef D6_FIL_IO_H
#define D6_FIL_IO_H
/// @file fil_io.h
/// The few I/O calls a firmware-in-the-loop harness needs, with two
/// implementations: semihost.c (ARM semihosting under QEMU, target build) and
/// host_io.c (POSIX stdio, host build). The harness logic is written once
/// against this interface, so both builds run the same code on the same bytes.
#include <stddef.h>

/// Command line (semihosting SYS_GET_CMDLINE / argv joined by spaces) into
/// buf; returns its length or -1.
int fil_cmdline(char *buf, int size);
/// Opens path for reading (write = 0) or writing/truncating (write = 1),
/// binary. Returns a handle ≥ 0 or -1.
int fil_open(const char *path, int write);
/// Reads up to n bytes; returns the count read (0 at end of file), -1 on error.
int fil_read(int fd, void *buf, int n);
/// Writes n bytes; returns 0 on success, -1 on error.
int fil_write(int fd, const void *buf, int n);
void fil_close(int fd);
/// Prints a message on the console (stderr on the host).
void fil_puts(const char *s);

/// The harness: called once by the target's Reset_Handler (startup.c; its
/// return value becomes QEMU's exit status, 0 or 1) or by the host main.
int fil_run(void);

/// Marks the start and the end of a counted region for the instruction
/// counting plugin (tests/fil/insn-plugin): the plugin is given the addresses
/// of these two functions and counts the guest instructions executed between
/// entering d6_insn_start and entering d6_insn_stop. Both are empty and never
/// inlined; the harness also measures an empty region to subtract the
/// marker overhead.
void d6_insn_start(void);
void d6_insn_stop(void);

#endif
