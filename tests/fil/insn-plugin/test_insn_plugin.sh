#!/usr/bin/env bash
# Test of the instruction-counting plugin on the d6fix FIL images: it loads,
# reports one count per marked region (1 empty + one per vector), the empty
# region costs a few instructions only, and two runs give identical counts.
# Usage: test_insn_plugin.sh PLUGIN GEN ELF_M4 ELF_M0P WORKDIR  (exit 77 = skipped)
set -uo pipefail
plugin=$1 gen=$2 elf_m4=$3 elf_m0p=$4 work=$5
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -f "$elf_m4" ] || [ ! -f "$elf_m0p" ]; then
  echo "SKIP: no FIL images (arm-none-eabi-gcc missing at configure time)"; exit 77
fi
command -v qemu-system-arm >/dev/null || { echo "SKIP: qemu-system-arm not installed"; exit 77; }
command -v arm-none-eabi-nm >/dev/null || { echo "SKIP: arm-none-eabi-nm not installed"; exit 77; }
mkdir -p "$work" && cd "$work" || exit 1
fail=0
"$gen" vec.bin 201 5 --in-range || exit 1
for t in "mps2-an386 $elf_m4 m4" "microbit $elf_m0p m0p"; do
  set -- $t
  r1=$(bash "$here/count.sh" "$plugin" "$1" "$2" c1-$3.txt -- d6fix-fil vec.bin o.bin) || { echo "FAIL $1 run"; fail=1; continue; }
  r2=$(bash "$here/count.sh" "$plugin" "$1" "$2" c2-$3.txt -- d6fix-fil vec.bin o.bin) || { echo "FAIL $1 run"; fail=1; continue; }
  echo "     $1: $r1"
  if [ "$(wc -l <c1-$3.txt)" -eq 202 ]; then echo "ok   $1: 202 regions"; else echo "FAIL $1: $(wc -l <c1-$3.txt) regions, want 202"; fail=1; fi
  ov=$(head -n 1 c1-$3.txt)
  if [ "$ov" -ge 1 ] && [ "$ov" -le 8 ]; then echo "ok   $1: empty region $ov instructions"; else echo "FAIL $1: empty region $ov"; fail=1; fi
  if cmp -s c1-$3.txt c2-$3.txt; then echo "ok   $1: repeatable counts"; else echo "FAIL $1: counts differ between runs"; fail=1; fi
  med=$(echo "$r1" | awk '{ print $2 }')
  if [ "$med" -gt 100 ]; then echo "ok   $1: median $med > 100"; else echo "FAIL $1: median $med"; fail=1; fi
done
# A bad argument makes QEMU refuse the plugin.
if qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -plugin "$plugin,bogus=1" \
     -kernel "$elf_m4" >/dev/null 2>&1; then echo "FAIL bad plugin argument accepted"; fail=1
else echo "ok   bad plugin argument rejected"; fi
exit $fail
