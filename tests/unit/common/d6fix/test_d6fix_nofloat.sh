#!/usr/bin/env bash
# d6fix is integer only. Two halves:
# 1. source: d6fix.c, d6fix.h, d6fix_tables.h and the generated d6fix_tables.c
#    (of the host build and of the firmware's cross build) must not mention
#    float or double, or carry a floating-point literal, outside comments
#    (the C preprocessor removes the comments). Only the host bridge
#    d6fix_params.{c,h} may, and it is not part of the firmware.
# 2. object code: the d6fix objects of the firmware cross build (the image
#    delta6-fw and the FIL harnesses fil-update-m4 / -m0p) hold no FPU
#    instruction (Cortex-M4, hard-float ABI: any v* mnemonic) and call no
#    soft-float, libm or 64-bit division helper (all targets).
# A file that is missing fails the test. Without arm-none-eabi binutils (no
# cross build) the object half cannot run: exit 77 after the source half.
set -uo pipefail
usage="usage: test_d6fix_nofloat.sh SRC_DIR HOST_TABLES_C FW_CROSS_DIR OBJDUMP NM"
dir=${1:?$usage} host_tables=${2:?$usage} cross=${3:?$usage} objdump=${4:-} nm=${5:-}
fail=0
bad() { echo "FAIL $*"; fail=1; }

# ---- 1. source ---------------------------------------------------------------
check_source() {
  local f=$1 out hits
  if [ ! -f "$f" ]; then bad "$f: missing"; return; fi
  if ! out=$(gcc -fpreprocessed -dD -E -P -x c "$f" 2>&1); then
    bad "$f: the preprocessor failed:"; echo "$out"; return
  fi
  [ -n "$out" ] || { bad "$f: empty after removing comments"; return; }
  hits=$(grep -nE '\b(float|double|long double)\b|[0-9]\.[0-9]*([eE][-+]?[0-9]+)?[fFlL]?\b|\b[0-9]+[eE][-+]?[0-9]+\b' <<<"$out")
  if [ -n "$hits" ]; then bad "$f uses floating point:"; echo "$hits"
  else echo "ok   $f: integer only"; fi
}
check_source "$dir/d6fix.c"
check_source "$dir/d6fix.h"
check_source "$dir/d6fix_tables.h"
check_source "$host_tables"

# ---- 2. object code of the firmware build --------------------------------------
if [ -z "$objdump" ] || [ -z "$nm" ] || ! [ -x "$objdump" ] || ! [ -x "$nm" ]; then
  [ $fail -eq 0 ] || exit 1
  echo "SKIP object half: arm-none-eabi objdump/nm not found, so there is no firmware cross build to check"
  exit 77
fi
check_source "$cross/generated/d6fix/d6fix_tables.c"
# Soft-float arithmetic/conversion helpers (AEABI and libgcc names), libm, and
# 64-bit division (the pipeline has none by design).
deny='^(__aeabi_([fd][a-z0-9]*|[a-z]*2[fd]|c[fd][a-z0-9]*|u?ldivmod)|__[a-z]*[sdtx]f[0-9]*|__float[a-z0-9]*|__fix[a-z0-9]*|__extend[a-z0-9]*|__trunc[a-z0-9]*|__unord[a-z0-9]*|(sin|cos|tan|asin|acos|atan|atan2|sqrt|exp|log|pow|fabs|floor|ceil|round|lround|fmod)[fl]?)$'
for target in delta6-fw fil-update-m4 fil-update-m0p; do
  for src in common/d6fix/d6fix.c generated/d6fix/d6fix_tables.c; do
    tdir="$cross/CMakeFiles/$target.dir"
    obj=$(find "$tdir" -path "*/$src.obj" -print -quit 2>/dev/null)
    if [ -z "$obj" ]; then bad "$target: no object for $src under $tdir (firmware cross build missing?)"; continue; fi
    calls=$("$nm" -u "$obj" | awk '{print $NF}' | grep -E "$deny")
    if [ -n "$calls" ]; then bad "$target $src: calls floating-point or 64-bit division helpers:"; echo "$calls"; continue; fi
    if [ "$target" != fil-update-m0p ]; then
      fpu=$("$objdump" -d "$obj" | awk -F'\t' '$3 ~ /^v[a-z]/ {print "  " $0}')
      if [ -n "$fpu" ]; then bad "$target $src: FPU instructions:"; echo "$fpu" | head -20; continue; fi
    fi
    n=$("$objdump" -d "$obj" | grep -cE '^ +[0-9a-f]+:')
    [ "$n" -gt 0 ] || [ "$src" != common/d6fix/d6fix.c ] || { bad "$target $src: no code disassembled"; continue; }
    what="no soft-float/libm/64-bit division call"
    [ "$target" = fil-update-m0p ] || what="no FPU instruction, $what"
    echo "ok   $target $src: $n instructions, $what"
  done
done
exit $fail
