#!/usr/bin/env bash
# aerobat-triage's command line: --help exits 0, no folder or an unknown option exits 2 with one
# line on stderr, and a folder without runs prints nothing.
set -u
exe=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$exe" --help >"$tmp/help" || fail "--help exited $?"
grep -q "RUN_DIR" "$tmp/help" || fail "--help does not name RUN_DIR"
"$exe" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 2 ] || fail "no argument exited $rc, not 2"
[ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "no argument: not one line on stderr"
"$exe" --frobnicate "$tmp" 2>/dev/null; rc=$?
[ "$rc" -eq 2 ] || fail "unknown option exited $rc, not 2"
out=$("$exe" "$tmp") || fail "an empty folder exited $?"
[ -z "$out" ] || fail "an empty folder printed '$out'"
echo "aerobat-triage command line: ok"
