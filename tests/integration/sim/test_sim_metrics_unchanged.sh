#!/usr/bin/env bash
# Every d6sim experiment's metrics.json (short variants, metrics_cases.txt)
# equals the one recorded before the loop wiring moved from sim/d6sim/session.cpp
# into host/nodes (metrics-baseline/NAME.json), within a relative 1e-12, and
# its CSV traces (9 significant digits, every sample) are byte-identical to
# the recorded ones (their SHA-256 digests, metrics-baseline/NAME.csv.sha256).
#   test_sim_metrics_unchanged.sh D6SIM [--record]
# --record rewrites the baseline (only when a change of the metrics is intended).
set -u
d6sim=$1
mode=${2:-check}
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
command -v python3 >/dev/null || { echo "SKIP: python3 not found"; exit 77; }
fails=0
while read -r name exp net rest; do
  case "$name" in ''|'#'*) continue ;; esac
  # shellcheck disable=SC2086
  if ! "$d6sim" experiment "$exp" --net "$net" --out "$out/$name" --no-plots $rest >"$out/$name.log" 2>&1; then
    echo "FAIL: $name: d6sim exited non-zero"; cat "$out/$name.log"; fails=$((fails + 1)); continue
  fi
  if [ "$mode" = "--record" ]; then
    cp "$out/$name/metrics.json" "$here/metrics-baseline/$name.json"
    (cd "$out/$name" && sha256sum -- *.csv) >"$here/metrics-baseline/$name.csv.sha256"
    echo "recorded $name"; continue
  fi
  if ! (cd "$out/$name" && sha256sum --quiet -c "$here/metrics-baseline/$name.csv.sha256"); then
    echo "FAIL: $name ($exp, $net): CSV traces differ from the recorded ones"; fails=$((fails + 1)); continue
  fi
  if python3 "$here/metrics_compare.py" "$here/metrics-baseline/$name.json" "$out/$name/metrics.json"; then
    echo "ok: $name ($exp, $net): metrics unchanged"
  else
    echo "FAIL: $name ($exp, $net): metrics differ from the recorded ones"; fails=$((fails + 1))
  fi
done <"$here/metrics_cases.txt"
[ "$fails" -eq 0 ] || exit 1
