#!/usr/bin/env bash
# Script test of build/bin/delta6-model: output alignment, malformed lines,
# exit status, blank lines, --help, usage errors, both variants.
set -uo pipefail
bin=${1:?usage: test_delta6_model_cli.sh path/to/delta6-model}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi
}

# --help explains every mode and option, exit 0.
"$bin" --help >"$tmp/help" 2>&1; rc=$?
check "help exit 0" test "$rc" -eq 0
for w in fk ik wrench inverse-wrench --variant original double-springs-roll-pitch \
         --check-range --warm "Exit status" blank; do
  check "help mentions $w" grep -q -- "$w" "$tmp/help"
done

# Usage errors: exit 2.
"$bin" >/dev/null 2>&1 </dev/null; check "no mode exit 2" test $? -eq 2
"$bin" frobnicate </dev/null >/dev/null 2>&1; check "bad mode exit 2" test $? -eq 2
"$bin" fk --variant nope </dev/null >/dev/null 2>&1; check "bad variant exit 2" test $? -eq 2
"$bin" fk --bogus </dev/null >/dev/null 2>&1; check "bad option exit 2" test $? -eq 2

# Good input: exit 0, one line per line, 6 numbers each; neutral pose z.
printf '0 0 0 0 0 0\n0.1 -0.2 0.3 0.2 -0.1 0.4\n' | "$bin" fk >"$tmp/fk" 2>"$tmp/fk.err"; rc=$?
check "fk exit 0" test "$rc" -eq 0
check "fk 2 lines" test "$(wc -l <"$tmp/fk")" -eq 2
check "fk 6 fields" awk 'NF != 6 { exit 1 }' "$tmp/fk"
check "fk neutral z" awk 'NR == 1 { exit !($3 > 0.1673 && $3 < 0.16731) }' "$tmp/fk"
check "fk stderr empty" test ! -s "$tmp/fk.err"

# Round trips through the CLI: ik(fk(θ)) = θ; inverse-wrench(wrench(θ)) = θ.
printf '0.1 -0.2 0.3 0.2 -0.1 0.4\n-0.5 0.5 0.2 -0.3 0.55 -0.6\n' >"$tmp/th"
for v in original double-springs-roll-pitch; do
  "$bin" fk --variant "$v" <"$tmp/th" | "$bin" ik --variant "$v" >"$tmp/ik"
  check "ik(fk) $v" awk 'NR == FNR { for (i = 1; i <= 6; i++) a[FNR, i] = $i; next }
    { for (i = 1; i <= 6; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d; if (d > 1e-12) exit 1 } }' \
    "$tmp/th" "$tmp/ik"
  "$bin" wrench --variant "$v" <"$tmp/th" | "$bin" inverse-wrench --variant="$v" >"$tmp/iw"
  check "inverse-wrench 12 fields $v" awk 'NF != 12 { exit 1 }' "$tmp/iw"
  check "inverse-wrench(wrench) $v" awk 'NR == FNR { for (i = 1; i <= 6; i++) a[FNR, i] = $i; next }
    { for (i = 1; i <= 6; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d; if (d > 1e-9) exit 1 } }' \
    "$tmp/th" "$tmp/iw"
done
# The variants differ in the moments about x and y only.
echo '0 0 0 0.1 0.1 0.1' | "$bin" wrench >"$tmp/w1"
echo '0 0 0 0.1 0.1 0.1' | "$bin" wrench --variant double-springs-roll-pitch >"$tmp/w2"
check "variants differ" test "$(cat "$tmp/w1")" != "$(cat "$tmp/w2")"

# Bad lines: `error REASON` in place, stderr names the line, exit 1, alignment kept.
cat >"$tmp/bad" <<'IN'
0 0 0 0 0 0
0 0 0 0 0
1 2 3 4 5 6 7
0 0 x 0 0 0
0 0 0 0 0 0abc

   	
nan 0 0 0 0 0
0 0 inf 0 0 0
0.1 0.1 0.1 0.1 0.1 0.1
IN
"$bin" fk <"$tmp/bad" >"$tmp/bad.out" 2>"$tmp/bad.err"; rc=$?
check "bad exit 1" test "$rc" -eq 1
check "bad aligned" test "$(wc -l <"$tmp/bad.out")" -eq "$(wc -l <"$tmp/bad")"
expect=("" "error count" "error count" "error malformed" "error malformed" "" "" "error non-finite" "error non-finite" "")
for i in "${!expect[@]}"; do
  n=$((i + 1))
  got=$(sed -n "${n}p" "$tmp/bad.out")
  case $n in
    1|10) check "line $n computed" test "$(echo "$got" | awk '{ print NF }')" -eq 6 ;;
    6|7) check "line $n blank" test -z "$got" ;;
    *) check "line $n '${expect[$i]}'" test "$got" = "${expect[$i]}" ;;
  esac
done
for n in 2 3 4 5 8 9; do
  check "stderr names line $n" grep -q "line $n:" "$tmp/bad.err"
done
check "stderr has no good lines" test "$(grep -c line "$tmp/bad.err")" -eq 6

# Unreachable IK, out-of-range inverse wrench and --check-range.
printf '0 0 0.4 0 0 0\n0 0 0.167 0 0 0\n' | "$bin" ik >"$tmp/u" 2>/dev/null; rc=$?
check "ik unreachable" test "$(sed -n 1p "$tmp/u")" = "error unreachable"
check "ik unreachable exit 1" test "$rc" -eq 1
check "ik next line ok" test "$(sed -n 2p "$tmp/u" | awk '{ print NF }')" -eq 6
echo '0 0 0 0 0 0.5' | "$bin" inverse-wrench >"$tmp/o" 2>/dev/null
check "inverse-wrench out-of-range" test "$(cat "$tmp/o")" = "error out-of-range"
echo '0.7 0 0 0 0 0' | "$bin" fk >/dev/null 2>&1; check "fk no range check by default" test $? -eq 0
echo '0.7 0 0 0 0 0' | "$bin" fk --check-range >"$tmp/r" 2>/dev/null
check "fk --check-range" test "$(cat "$tmp/r")" = "error out-of-range"

# Long line, empty input, no trailing newline.
{ printf '0 %.0s' $(seq 1 3000); echo; echo '0 0 0 0 0 0'; } | "$bin" fk >"$tmp/l" 2>/dev/null; rc=$?
check "too-long line" test "$(sed -n 1p "$tmp/l")" = "error too-long"
check "after too-long" test "$(wc -l <"$tmp/l")" -eq 2
"$bin" fk </dev/null >"$tmp/e"; check "empty input exit 0" test $? -eq 0
check "empty input no output" test ! -s "$tmp/e"
printf '0 0 0 0 0 0' | "$bin" wrench >"$tmp/n"; check "no trailing newline" test "$(wc -l <"$tmp/n")" -eq 1

# A NUL byte: an error for that line (not a hidden tail or a split line), output stays aligned.
printf '0 0 0 0 0 0\0 junk\n0 0 0\0 0 0 0\n0 0 0 0 0 0\n' | "$bin" fk >"$tmp/z" 2>"$tmp/z.err"; rc=$?
check "NUL exit 1" test "$rc" -eq 1
check "NUL lines aligned" test "$(wc -l <"$tmp/z")" -eq 3
check "NUL line 1 error" test "$(sed -n 1p "$tmp/z")" = "error nul"
check "NUL line 2 error" test "$(sed -n 2p "$tmp/z")" = "error nul"
check "after NUL computed" test "$(sed -n 3p "$tmp/z" | wc -w)" -eq 6
check "NUL named on stderr" grep -q 'line 2: a NUL byte' "$tmp/z.err"

# --warm gives the same solutions.
"$bin" wrench <"$tmp/th" | "$bin" inverse-wrench --warm >"$tmp/iw2"
check "--warm same" awk 'NR == FNR { for (i = 1; i <= 12; i++) a[FNR, i] = $i; next }
  { for (i = 1; i <= 12; i++) { d = $i - a[FNR, i]; if (d < 0) d = -d; if (d > 1e-9) exit 1 } }' \
  "$tmp/iw" "$tmp/iw2"
exit $fail
