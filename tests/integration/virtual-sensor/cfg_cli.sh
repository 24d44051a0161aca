#!/usr/bin/env bash
# delta6-cfg: writes a record, prints it back, edits it (--from), refuses bad
# values (exit 2) and reports a corrupted record (exit 1, CRC mismatch).
set -u
bin=$1 fail=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check() { if ! eval "$1"; then echo "FAIL: $1"; fail=1; fi; }
"$bin" --out "$tmp/a" --zero 100,200,300,400,500,600 --variant double-springs-roll-pitch --node 7 --fd >/dev/null
check '[ "$(stat -c %s "$tmp/a")" -eq 40 ]'
out=$("$bin" --print "$tmp/a")
check 'grep -q "zero_counts: 100 200 300 400 500 600" <<<"$out"'
check 'grep -q "variant: double-springs-roll-pitch" <<<"$out"'
check 'grep -q "node_id: 7" <<<"$out"'
check 'grep -q "layout: fd" <<<"$out"'
"$bin" --out "$tmp/b" --from "$tmp/a" --signs 1,-1,1,-1,1,-1 --classic --rate 500 >/dev/null
out=$("$bin" --print "$tmp/b")
check 'grep -q "joint_sign: +1 -1 +1 -1 +1 -1" <<<"$out"'
check 'grep -q "zero_counts: 100 200" <<<"$out"'
check 'grep -q "rate_hz: 500" <<<"$out"'
out_a=$("$bin" --print "$tmp/a")
# The config CRC tells records apart (it is not the CRC residue of the image).
check '[ "$(grep config_crc <<<"$out_a")" != "$(grep config_crc <<<"$out")" ]'
"$bin" --out "$tmp/c" --zero 1,2,3,4,5,16384 2>/dev/null; check '[ $? -eq 2 ]'
"$bin" --out "$tmp/c" --signs 1,1,0,1,1,1 2>/dev/null; check '[ $? -eq 2 ]'
"$bin" --out "$tmp/c" --rate 5000 >/dev/null; check '[ $? -eq 0 ]'
"$bin" --out "$tmp/c" --rate 5001 2>/dev/null; check '[ $? -eq 2 ]'
printf '\x55' | dd of="$tmp/a" bs=1 seek=12 conv=notrunc 2>/dev/null
"$bin" --print "$tmp/a" >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
check 'grep -q "CRC mismatch" "$tmp/err"'
# A directory and a truncated file are said as such (not "erased" / "CRC mismatch").
"$bin" --print "$tmp" >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
check 'grep -q "is a directory" "$tmp/err"'
head -c 20 "$tmp/b" > "$tmp/short"
"$bin" --print "$tmp/short" >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
check 'grep -q "truncated: 20 of 40 bytes" "$tmp/err"'
"$bin" --out "$tmp/d" --from "$tmp/short" >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
check 'grep -q "truncated" "$tmp/err" && [ ! -e "$tmp/d" ]'
# --out with --print is refused, not half done.
"$bin" --out "$tmp/e" --print "$tmp/b" >/dev/null 2>"$tmp/err"; check '[ $? -eq 2 ]'
check '[ ! -e "$tmp/e" ] && grep -q "exclude each other" "$tmp/err"'
# A record with an empty stream content does not load (the firmware would boot with defaults).
cp "$tmp/b" "$tmp/empty"
printf '\x00' | dd of="$tmp/empty" bs=1 seek=27 conv=notrunc 2>/dev/null
python3 - "$tmp/empty" <<'PY'
import sys, zlib
p = sys.argv[1]; b = bytearray(open(p, "rb").read())
b[36:40] = zlib.crc32(bytes(b[:36])).to_bytes(4, "little")
open(p, "wb").write(b)
PY
"$bin" --print "$tmp/empty" >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
check 'grep -q "out of range" "$tmp/err" || grep -qi "value" "$tmp/err"'
# --out through a temporary file: an unwritable target leaves the old file and no temporary.
cp "$tmp/b" "$tmp/keep"; before=$(md5sum < "$tmp/keep")
mkdir "$tmp/ro"; cp "$tmp/b" "$tmp/ro/rec"; chmod 555 "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then
  "$bin" --out "$tmp/ro/rec" --rate 7 >/dev/null 2>"$tmp/err"; check '[ $? -eq 1 ]'
  check '[ "$(ls "$tmp/ro")" = rec ]'
fi
chmod 755 "$tmp/ro"
"$bin" --out "$tmp/keep" --from "$tmp/keep" --rate 9 >/dev/null; check '[ $? -eq 0 ]'
check '[ "$(md5sum < "$tmp/keep")" != "$before" ] && [ "$(ls "$tmp" | grep -c tmp-)" -eq 0 ]'
check '"$bin" --print "$tmp/keep" | grep -q "rate_hz: 9"'
[ $fail -eq 0 ] && echo "ok: delta6-cfg"
exit $fail
