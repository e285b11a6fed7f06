#!/usr/bin/env bash
# Run the real gyrochain binary and check its exit status and output.
# usage: run_cli.sh EXIT REGEX [--no-file PATH] [--stdin FILE] [--fixed] -- COMMAND ARGS...
#   EXIT   expected exit status
#   REGEX  extended regex: for EXIT 0 it must match stdout; otherwise stderr must be exactly
#          one line, start with "gyrochain: error: " and match REGEX
#   --no-file PATH   PATH must not exist afterwards (no partial output on failure)
#   --fixed          REGEX is a fixed string
set -u
expected=$1
regex=$2
shift 2
nofile=""
stdin=/dev/null
grepmode=-E
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case "$1" in
    --no-file) nofile=$2; shift 2 ;;
    --stdin) stdin=$2; shift 2 ;;
    --fixed) grepmode=-F; shift ;;
    *) echo "run_cli.sh: unknown option $1" >&2; exit 99 ;;
  esac
done
[ "${1:-}" = "--" ] && shift
[ -n "$nofile" ] && rm -f "$nofile"
out=$(mktemp)
err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" <"$stdin" >"$out" 2>"$err"
rc=$?
fail() {
  echo "FAIL: $*"
  echo "command: $*" >/dev/null
  echo "--- exit status: $rc (expected $expected)"
  echo "--- stdout (first 20 lines):"; head -n 20 "$out"
  echo "--- stderr:"; cat "$err"
  exit 1
}
[ "$rc" -eq "$expected" ] || fail "exit status"
if [ "$expected" -eq 0 ]; then
  grep "$grepmode" -q -- "$regex" "$out" || fail "stdout does not match /$regex/"
else
  lines=$(wc -l <"$err")
  [ "$lines" -eq 1 ] || fail "stderr has $lines lines, expected exactly 1"
  grep -q '^gyrochain: error: ' "$err" || fail "stderr does not start with 'gyrochain: error: '"
  grep "$grepmode" -q -- "$regex" "$err" || fail "stderr does not match /$regex/"
  [ ! -s "$out" ] || fail "stdout is not empty on an error"
fi
if [ -n "$nofile" ] && [ -e "$nofile" ]; then fail "output file $nofile was left behind"; fi
exit 0
