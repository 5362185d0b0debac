#!/usr/bin/env bash
# tools/perf-report without running a benchmark: --list names the tables, each table of
# docs/PERFORMANCE.md names its `tools/perf-report TABLE` and each listed table is named there,
# --dry-run prints a table's commands, and bad usage exits 2 with a message.
# Usage: perf_report_test.sh SOURCE_DIR
set -uo pipefail
src=$1
report=$src/tools/perf-report
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

list=$("$report" --list) || fail "--list: exit status $?"
names=$(echo "$list" | awk '{print $1}')
[ "$(echo "$names" | wc -l)" -ge 10 ] || fail "--list names only: $names"
documented=$(grep -o 'tools/perf-report [a-z][a-z-]*' "$src/docs/PERFORMANCE.md" | awk '{print $2}' | sort -u)
# No `echo | grep -q` anywhere: under pipefail that pipeline fails on its own when grep exits
# before echo has written (it failed once in the suite); a here-string or [[ ]] has no pipe.
has_line() { [[ $'\n'"$1"$'\n' == *$'\n'"$2"$'\n'* ]]; }
for n in $names; do
  has_line "$documented" "$n" || fail "table $n is not named in docs/PERFORMANCE.md"
done
for n in $documented; do
  has_line "$names" "$n" || fail "docs/PERFORMANCE.md names tools/perf-report $n, not in --list"
done

out=$("$report" --dry-run kinematics 2>&1) || fail "--dry-run kinematics: exit status $?"
grep -q '^+ cmake --build --preset release --target zenith_controller_kinematics_bench' <<<"$out" ||
  fail "--dry-run kinematics builds nothing: $out"
grep -q '^+ build/release/controller/kinematics/zenith_controller_kinematics_bench' <<<"$out" ||
  fail "--dry-run kinematics runs no benchmark: $out"
out=$("$report" --dry-run --no-build control 2>&1)
grep -q 'cmake' <<<"$out" && fail "--no-build still builds: $out"

expect_usage_error() {  # expect_usage_error PATTERN ARGS...
  local pattern=$1 err rc
  shift
  err=$("$report" "$@" 2>&1 >/dev/null)
  rc=$?
  [ "$rc" -eq 2 ] || fail "perf-report $*: exit status $rc, expected 2"
  grep -q "$pattern" <<<"$err" || fail "perf-report $*: stderr '$err' lacks '$pattern'"
}
expect_usage_error 'which table' 
expect_usage_error "no table 'nope'" nope
expect_usage_error 'unknown option --bogus' --bogus kinematics
expect_usage_error 'one table at a time' kinematics control

[ "$failures" -eq 0 ] && echo "perf-report: all checks passed"
exit $((failures > 0))
