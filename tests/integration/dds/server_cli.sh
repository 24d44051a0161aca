#!/usr/bin/env bash
# d6-server's command line: --help and --print-config exit 0; a bad option,
# a bad profile, a bad key and a missing security config exit 2 with a
# message naming the problem; --insecure says so.
set -u
srv=$1
fail() { echo "FAIL: $*"; exit 1; }
"$srv" --help >/dev/null || fail "--help"
out=$("$srv" --print-config) || fail "--print-config"
grep -q "side_timeout_s" <<<"$out" || fail "--print-config lacks session.side_timeout_s"
"$srv" --no-such-option >/dev/null 2>&1; [ $? = 2 ] || fail "an unknown option must exit 2"
err=$("$srv" --net terrible --insecure 2>&1); [ $? = 2 ] || fail "a bad --net must exit 2"
grep -q "net.profile" <<<"$err" || fail "the error names net.profile: $err"
err=$("$srv" --set session.nope=1 --insecure 2>&1); [ $? = 2 ] || fail "an unknown key must exit 2"
grep -q "session.nope" <<<"$err" || fail "the error names the key: $err"
err=$("$srv" --set session.side_timeout_s=-1 --insecure 2>&1); [ $? = 2 ] || fail "a negative timeout must exit 2"
err=$("$srv" --storage "" 2>&1); [ $? = 2 ] || fail "no security config must exit 2"
grep -q "Security is on by default" <<<"$err" || fail "and say why: $err"
err=$("$srv" --xml /nonexistent.xml 2>&1); [ $? = 1 ] || fail "an unreadable XML must exit 1"
grep -q "/nonexistent.xml" <<<"$err" || fail "naming the file: $err"
echo PASS
