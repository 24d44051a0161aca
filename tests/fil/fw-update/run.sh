#!/usr/bin/env bash
# FIL: runs the update harness on QEMU (M4, M0+) and compares its frames with
# the host build's, byte for byte. Exit 77 when QEMU or the cross build is
# missing (says why).
set -euo pipefail
dir=$1 host=$2
command -v qemu-system-arm >/dev/null || { echo "SKIP: qemu-system-arm not installed"; exit 77; }
for c in m4 m0p; do
  [ -f "$dir/fil-update-$c.elf" ] || { echo "SKIP: $dir/fil-update-$c.elf not built (arm-none-eabi-gcc missing?)"; exit 77; }
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$host" > "$tmp/host.txt"
n=$(wc -l < "$tmp/host.txt")
[ "$n" -ge 16 ] || { echo "FAIL: host harness printed $n lines"; exit 1; }
for cm in m4:mps2-an386 m0p:microbit; do
  c=${cm%%:*} m=${cm#*:}
  timeout 30 qemu-system-arm -M "$m" -nographic -monitor none -serial none \
    -chardev file,id=sh0,path="$tmp/$c.txt" -semihosting-config enable=on,target=native,chardev=sh0 \
    -kernel "$dir/fil-update-$c.elf" || { echo "FAIL: $c harness exited $?"; exit 1; }
  if ! cmp -s "$tmp/host.txt" "$tmp/$c.txt"; then
    echo "FAIL: $c frames differ from the host's:"; diff "$tmp/host.txt" "$tmp/$c.txt" | head; exit 1
  fi
  echo "ok: $c ($m) $n updates, frames identical to the host build"
done
