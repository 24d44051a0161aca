#!/usr/bin/env bash
# `delta6-model fk|wrench --fixed` runs the fixed-point pipeline: results agree
# with the double model within the error budget at the quantised angles,
# out-of-range angles give `error out-of-range`, other modes are refused.
set -uo pipefail
bin=${1:?usage: test_delta6_model_fixed.sh path/to/delta6-model}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { local name=$1; shift; if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi; }
# θ on the count grid (k·2π/16383), so both see the same angles
awk 'BEGIN { srand(7); pi = 3.14159265358979323846
  for (n = 0; n < 200; n++) { line = ""
    for (i = 0; i < 6; i++) { k = int(rand() * 3129) - 1564; line = line sprintf(" %.17g", k * 2 * pi / 16383) }
    print substr(line, 2) } }' >"$tmp/th"
for v in original double-springs-roll-pitch; do
  "$bin" fk --variant "$v" <"$tmp/th" >"$tmp/fk_d"
  "$bin" fk --fixed --variant "$v" <"$tmp/th" >"$tmp/fk_f"; rc=$?
  check "fk --fixed exit 0 ($v)" test "$rc" -eq 0
  check "fk --fixed within 5 um / 0.1 mrad ($v)" awk 'NR == FNR { for (i = 1; i <= 6; i++) a[FNR, i] = $i; next }
    { for (i = 1; i <= 6; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d
        if ((i <= 3 && d > 5e-6) || (i > 3 && d > 1e-4)) exit 1 } } END { if (FNR != 200) exit 1 }' \
    "$tmp/fk_d" "$tmp/fk_f"
  "$bin" wrench --variant "$v" <"$tmp/th" >"$tmp/w_d"
  "$bin" wrench --fixed --variant "$v" <"$tmp/th" >"$tmp/w_f"; rc=$?
  check "wrench --fixed exit 0 ($v)" test "$rc" -eq 0
  check "wrench --fixed within 0.02 N / 0.5 mN m ($v)" awk 'NR == FNR { for (i = 1; i <= 6; i++) a[FNR, i] = $i; next }
    { for (i = 1; i <= 6; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d
        if ((i <= 3 && d > 0.02) || (i > 3 && d > 5e-4)) exit 1 } } END { if (FNR != 200) exit 1 }' \
    "$tmp/w_d" "$tmp/w_f"
done
# quantisation: an angle between two counts is rounded to the nearest count
printf '0.0001 0 0 0 0 0\n0 0 0 0 0 0\n' | "$bin" fk --fixed >"$tmp/q"
check "sub-count angle rounds to zero" awk 'NR == 1 { for (i = 1; i <= 6; i++) a[i] = $i; next }
  { for (i = 1; i <= 6; i++) if ($i != a[i]) exit 1 }' "$tmp/q"
# out of range (|θ| > 0.6 rad) and beyond half a turn: an error line, not a number
printf '0.61 0 0 0 0 0\n0 0 0 0 0 -0.7\n0 0 0 4 0 0\n0.1 0 0 0 0 0\n' | "$bin" wrench --fixed >"$tmp/r" 2>"$tmp/r.err"; rc=$?
check "out-of-range exit 1" test "$rc" -eq 1
check "out-of-range lines" test "$(head -n 3 "$tmp/r" | grep -c '^error out-of-range$')" -eq 3
check "in-range line after errors" awk 'NR == 4 { exit !(NF == 6) }' "$tmp/r"
# malformed lines keep the CLI's usual handling
printf 'x 0 0 0 0 0\n' | "$bin" fk --fixed >"$tmp/m" 2>/dev/null
check "malformed line" grep -q '^error malformed$' "$tmp/m"
# modes without a fixed-point backend are usage errors
"$bin" ik --fixed </dev/null >/dev/null 2>&1; check "ik --fixed exit 2" test $? -eq 2
"$bin" inverse-wrench --fixed </dev/null >/dev/null 2>&1; check "inverse-wrench --fixed exit 2" test $? -eq 2
"$bin" --help | grep -q -- --fixed; check "help mentions --fixed" test $? -eq 0
exit $fail
