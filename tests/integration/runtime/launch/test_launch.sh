#!/usr/bin/env bash
# d6-launch with small shell processes: a clean stop at --duration (logs kept,
# output prefixed, post: commands run), pre: commands (in order, before the
# processes; a failing one starts nothing), an unexpected exit (named with its
# status, the others stopped, exit 1), a process that ignores SIGINT/SIGTERM
# (SIGKILL after the bounded waits, its whole process group, exit 1), SIGINT
# to the launcher (clean stop, exit 0), launch-file errors naming the key
# (exit 2), --skip, and the shipped launch files expand (--dry-run).
set -u
bin=$(readlink -f "$1") src=$(readlink -f "$2")
fail=0
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
no() { echo "FAIL: $*"; fail=1; }

# 1. Clean stop at --duration.
cat >"$t/ok.yaml" <<'Y'
vars:
  word: "hi-${net}"
processes:
  - name: a
    argv: [sh, -c, 'echo "a says $W"; echo "a pid $$" >&2; trap "echo a stopping; exit 0" INT; while :; do sleep 0.05; done']
    env: {W: "${word}"}
  - name: rec
    role: recorder
    after: a
    delay_s: 0.2
    argv: [sh, -c, 'trap "echo rec stopping; exit 0" INT; while :; do sleep 0.05; done']
post:
  - name: p1
    argv: [sh, -c, 'echo post out=${out} dur=${duration}']
Y
out=$("$bin" "$t/ok.yaml" --out "$t/o1" --duration 0.5 --net poor 2>"$t/err1"); rc=$?
[ $rc -eq 0 ] || no "clean run exited $rc: $(cat "$t/err1")"
grep -q '^a  *| a says hi-poor$' <<<"$out" || no "prefixed stdout of a: $out"
grep -q 'a pid' "$t/o1/logs/a.log" || no "a's stderr not in a.log"
grep -q 'a stopping' "$t/o1/logs/a.log" || no "a did not get SIGINT"
grep -q 'rec stopping' "$t/o1/logs/rec.log" || no "recorder not stopped"
grep -q "post out=$t/o1 dur=0.5" "$t/o1/logs/p1.log" || no "post command did not run with its variables"
# the recorder stops after the others
ra=$(grep -n 'signal process=a ' "$t/err1" | cut -d: -f1); rr=$(grep -n 'signal process=rec ' "$t/err1" | cut -d: -f1)
[ -n "$ra" ] && [ -n "$rr" ] && [ "$ra" -lt "$rr" ] || no "recorder not stopped last"

# 2. Unexpected exit: named with its status, others stopped, exit 1, post skipped.
cat >"$t/bad.yaml" <<'Y'
processes:
  - name: steady
    argv: [sh, -c, 'trap "exit 0" INT; while :; do sleep 0.05; done']
  - name: crasher
    delay_s: 0.2
    argv: [sh, -c, 'sleep 0.1; exit 3']
post:
  - name: never
    argv: [sh, -c, 'echo ran']
Y
"$bin" "$t/bad.yaml" --out "$t/o2" --duration 20 >/dev/null 2>"$t/err2"; rc=$?
[ $rc -eq 1 ] || no "unexpected exit: launcher exited $rc, want 1"
tail -1 "$t/err2" | grep -q 'crasher exited unexpectedly (exit status 3)' || no "last line does not name crasher: $(tail -1 "$t/err2")"
[ -e "$t/o2/logs/never.log" ] && no "post ran after a failure"

# 2b. pre: commands run to their end, in order, before any process; a failing one starts nothing.
cat >"$t/pre.yaml" <<'Y'
pre:
  - name: mk
    argv: [sh, -c, 'mkdir -p "${out}/made" && echo one >"${out}/made/order"']
  - name: mk2
    argv: [sh, -c, 'echo two >>"${out}/made/order"']
processes:
  - name: user
    argv: [sh, -c, 'cat "${out}/made/order"; trap "exit 0" INT; while :; do sleep 0.05; done']
Y
"$bin" "$t/pre.yaml" --out "$t/o2b" --duration 0.3 >"$t/out2b" 2>"$t/err2b"; rc=$?
[ $rc -eq 0 ] || no "pre: launcher exited $rc: $(cat "$t/err2b")"
[ "$(cat "$t/o2b/logs/user.log" 2>/dev/null | head -2 | tr '\n' ' ')" = "one two " ] || no "pre: commands did not run in order before the process"
cat >"$t/prebad.yaml" <<'Y'
pre:
  - {name: broken, argv: [sh, -c, 'exit 4']}
processes:
  - {name: never, argv: [sh, -c, 'echo started']}
Y
"$bin" "$t/prebad.yaml" --out "$t/o2c" --duration 0.3 >/dev/null 2>"$t/err2c"; rc=$?
[ $rc -eq 1 ] || no "failing pre: launcher exited $rc, want 1"
grep -q 'pre command broken failed' "$t/err2c" || no "failing pre: not named: $(tail -1 "$t/err2c")"
[ -e "$t/o2c/logs/never.log" ] && no "a process started after a failing pre: command"

# 3. A process that ignores SIGINT and SIGTERM, with a grandchild: SIGKILL to the group.
cat >"$t/stuck.yaml" <<'Y'
processes:
  - name: stuck
    argv: [sh, -c, 'trap "" INT TERM; sleep 300 & echo "child $!"; while :; do sleep 0.05; done']
Y
"$bin" "$t/stuck.yaml" --out "$t/o3" --duration 0.3 --stop-wait 0.2 --term-wait 0.2 >/dev/null 2>"$t/err3"; rc=$?
[ $rc -eq 1 ] || no "stuck process: launcher exited $rc, want 1"
grep -q 'process=stuck result="needed SIGKILL"' "$t/err3" || no "SIGKILL not reported"
child=$(sed -n 's/^child //p' "$t/o3/logs/stuck.log")
if [ -n "$child" ]; then
  for _ in $(seq 50); do kill -0 "$child" 2>/dev/null || break; sleep 0.05; done
  kill -0 "$child" 2>/dev/null && { no "grandchild $child survived"; kill -9 "$child"; }
else
  no "no grandchild pid in the log"
fi

# 4. SIGINT to the launcher: clean stop, exit 0.
"$bin" "$t/ok.yaml" --out "$t/o4" >/dev/null 2>"$t/err4" &
lp=$!
for _ in $(seq 100); do grep -q 'process=rec ' "$t/err4" && break; sleep 0.05; done
kill -INT $lp
for _ in $(seq 200); do kill -0 $lp 2>/dev/null || break; sleep 0.05; done
if kill -0 $lp 2>/dev/null; then no "launcher did not stop on SIGINT"; kill -9 $lp; fi
wait $lp; rc=$?
[ $rc -eq 0 ] || no "SIGINT: launcher exited $rc, want 0: $(tail -2 "$t/err4")"

# 5. Launch-file errors name the entry and key (exit 2, one line).
expect2() { # expect2 PATTERN YAML
  printf '%s\n' "$2" >"$t/e.yaml"
  "$bin" "$t/e.yaml" --out "$t/o5" >/dev/null 2>"$t/err5"; local rc=$?
  [ $rc -eq 2 ] || no "bad file ($1): exit $rc, want 2"
  grep -q -- "$1" "$t/err5" || no "bad file: message lacks '$1': $(cat "$t/err5")"
  [ "$(wc -l <"$t/err5")" -eq 1 ] || no "bad file ($1): not one line"
}
expect2 'processes\[0\].argv: missing' 'processes: [{name: a}]'
expect2 'processes\[1\].after' $'processes:\n  - {name: a, argv: [true]}\n  - {name: b, argv: [true], after: zz}'
expect2 'unknown variable ${nope}' 'processes: [{name: a, argv: [echo, "${nope}"]}]'
expect2 'processes\[0\].colour: unknown key' 'processes: [{name: a, argv: [true], colour: red}]'
expect2 "'a' is used twice" $'processes:\n  - {name: a, argv: [true]}\n  - {name: a, argv: [true]}'
expect2 'processes\[0\].delay_s' 'processes: [{name: a, argv: [true], delay_s: -1}]'
expect2 'processes\[0\].role' 'processes: [{name: a, argv: [true], role: boss}]'
"$bin" --help | grep -q 'd6-launch' || no "--help"
"$bin" >/dev/null 2>&1; [ $? -eq 2 ] || no "no arguments: want exit 2"

# 5b. --skip: the skipped process is not started; what comes after it starts
# when it would have; an unknown name is exit 2.
cat >"$t/skip.yaml" <<'Y'
processes:
  - name: a
    argv: [sh, -c, 'echo a ran; trap "exit 0" INT; while :; do sleep 0.05; done']
  - name: b
    after: a
    delay_s: 0.1
    argv: [sh, -c, 'echo b ran; trap "exit 0" INT; while :; do sleep 0.05; done']
Y
"$bin" "$t/skip.yaml" --out "$t/o5" --duration 0.4 --skip a >"$t/out5" 2>"$t/err5"; rc=$?
[ $rc -eq 0 ] || no "--skip run exited $rc: $(cat "$t/err5")"
grep -q 'b ran' "$t/out5" || no "--skip a: b (after a) did not start"
grep -q 'a ran' "$t/out5" && no "--skip a: a was started"
grep -q 'event=skip process=a' "$t/err5" || no "--skip a: not logged"
"$bin" "$t/skip.yaml" --out "$t/o5" --duration 0.4 --skip zz >/dev/null 2>"$t/err5"; rc=$?
[ $rc -eq 2 ] && grep -q 'skip zz: no such process' "$t/err5" || no "--skip zz: want exit 2 naming it, got $rc: $(cat "$t/err5")"

# 6. The shipped launch files expand with every variable known.
for f in bilateral leader follower; do
  "$bin" "$src/sim/launch/$f.yaml" --dry-run --out "$t/o6" >"$t/dry" 2>&1 || no "$f.yaml does not expand: $(cat "$t/dry")"
done
grep -q 'post metrics: .*/d6-log metrics .*/run.lcmlog' <(cd "$t" && "$bin" "$src/sim/launch/bilateral.yaml" --dry-run --out o6) \
  || no "bilateral.yaml: no d6-log metrics post command"

[ $fail -eq 0 ] && echo "ok: d6-launch"
exit $fail
