#!/usr/bin/env bash
# Instruction count per marked region of a FIL image under QEMU.
# Usage: count.sh PLUGIN.so MACHINE ELF OUTFILE -- SEMIHOSTING-ARGS...
#   e.g. count.sh libd6_insn_count.so mps2-an386 img.elf counts.txt -- prog in.bin out.bin
# Writes one count per region to OUTFILE (the first region is the empty one:
# marker overhead) and prints "median N overhead O regions R", where N is the
# median over regions 2.. minus the overhead. Markers are the functions
# d6_insn_start / d6_insn_stop (tests/fil/d6fix/fil_io.h).
set -euo pipefail
plugin=$1 machine=$2 elf=$3 out=$4; shift 4
[ "${1:-}" = "--" ] && shift
args=""
for a in "$@"; do args="$args,arg=$a"; done
sym() { arm-none-eabi-nm "$elf" | awk -v s="$1" '$3 == s { print "0x" $1 }'; }
start=$(sym d6_insn_start) stop=$(sym d6_insn_stop)
[ -n "$start" ] && [ -n "$stop" ] || { echo "count.sh: no d6_insn_start/d6_insn_stop in $elf" >&2; exit 1; }
timeout 120 qemu-system-arm -M "$machine" -nographic -monitor none -serial none \
  -semihosting-config "enable=on,target=native$args" \
  -plugin "$plugin,start=$start,stop=$stop,out=$out" -kernel "$elf"
o=$(head -n 1 "$out")
n=$(($(wc -l <"$out") - 1))
[ "$n" -gt 0 ] || { echo "count.sh: no regions in $out" >&2; exit 1; }
m=$(tail -n +2 "$out" | sort -n | awk -v n="$n" '{ v[NR] = $1 }
  END { print (n % 2) ? v[(n + 1) / 2] : int((v[n / 2] + v[n / 2 + 1]) / 2) }')
echo "median $((m - o)) overhead $o regions $n"
