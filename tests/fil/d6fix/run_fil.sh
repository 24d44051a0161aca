#!/usr/bin/env bash
# Firmware-in-the-loop test of d6fix: 12,000 seeded vectors (pipeline,
# angles outside the workspace, primitives; valid, out of range, wrap-around,
# malformed, unreachable, singular, both variants) run
# through the host build and the Cortex-M4 and Cortex-M0+ builds under QEMU;
# the three output files must be byte-identical. Also checks that the target
# images contain no floating-point code from the library.
# Usage: run_fil.sh GEN HOST ELF_M4 ELF_M0P WORKDIR   (exit 77 = skipped)
set -uo pipefail
gen=$1 host=$2 elf_m4=$3 elf_m0p=$4 work=$5
if [ -z "$elf_m4" ] || [ ! -f "$elf_m4" ] || [ ! -f "$elf_m0p" ]; then
  echo "SKIP: arm-none-eabi-gcc was not found at configure time, no FIL images"; exit 77
fi
if ! command -v qemu-system-arm >/dev/null; then
  echo "SKIP: qemu-system-arm not installed"; exit 77
fi
mkdir -p "$work" && cd "$work" || exit 1
rm -f vec.bin out-*.bin
fail=0
"$gen" vec.bin 12000 20261213 || { echo "FAIL vector generation"; exit 1; }
"$host" vec.bin out-host.bin || { echo "FAIL host run"; exit 1; }
run_qemu() { # machine elf out
  timeout 60 qemu-system-arm -M "$1" -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native,arg=d6fix-fil,arg=vec.bin,arg="$3" -kernel "$2"
}
for t in "mps2-an386 $elf_m4 out-m4.bin" "microbit $elf_m0p out-m0p.bin"; do
  set -- $t
  if ! run_qemu "$1" "$2" "$3"; then echo "FAIL qemu $1 exit status"; fail=1; continue; fi
  if cmp -s out-host.bin "$3"; then
    echo "ok   $1: $(( ($(stat -c %s "$3") - 16) / 176 )) outputs bit-identical to the host"
  else
    echo "FAIL $1: outputs differ from the host build"; cmp out-host.bin "$3" | head -3; fail=1
  fi
done
# The output must contain successes and each failure kind (sanity of the vectors).
# status is the first i32 of each 176-byte record after the 16-byte header.
stats=$(od -A n -t d4 -w176 -j 16 -v out-host.bin | awk '{c[$1]++} END {for (k in c) printf "%s:%d ", k, c[k]}')
echo "     statuses (code:count): $stats"
for code in 0 1 2 3 4; do
  case " $stats" in *" $code:"*) ;; *) echo "FAIL no vector with status $code"; fail=1 ;; esac
done
# No floating point in the library on the FPU-less target: no soft-float helpers.
if command -v arm-none-eabi-nm >/dev/null; then
  fp=$(arm-none-eabi-nm "$elf_m0p" | grep -E ' __aeabi_[fd](add|sub|mul|div|cmp|2|ix|ui)| __(add|sub|mul|div)[sd]f3' || true)
  if [ -n "$fp" ]; then echo "FAIL floating-point helpers in the M0+ image: $fp"; fail=1
  else echo "ok   no floating-point helpers in the M0+ image"; fi
fi
exit $fail
