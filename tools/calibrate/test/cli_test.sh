#!/usr/bin/env bash
# zenith-calibrate's command line: help, and exit status 2 with a message naming what is wrong.
# Usage: cli_test.sh PATH/TO/zenith-calibrate
set -uo pipefail
tool=$1
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error NAME TEXT -- ARGS...: exit status 2 and TEXT in stderr.
expect_error() {
  local name=$1 text=$2
  shift 3
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
  local status=$?
  [[ $status == 2 ]] || fail "$name: exit status $status, expected 2"
  grep -qF -- "$text" "$tmp/err" || fail "$name: stderr has no '$text': $(cat "$tmp/err")"
}

"$tool" --help >"$tmp/out" 2>&1 || fail "help: exit status $?"
grep -q "fit" "$tmp/out" || fail "help names no fit subcommand"
expect_error no-subcommand "A subcommand is required" --
expect_error missing "zenith-calibrate: $tmp/nowhere: no such file or folder" -- fit "$tmp/nowhere"
mkdir "$tmp/empty"
expect_error empty "$tmp/empty: no telemetry.csv in it" -- fit "$tmp/empty"
printf 't_s,state\n0,2\n' >"$tmp/telemetry.csv"
expect_error columns "no column est_valid (is it a bench telemetry.csv?)" -- fit "$tmp/telemetry.csv"
printf 'control: {joints: {max_degs: 3}}\n' >"$tmp/acu.yaml"
expect_error acu "acu.yaml:1: control.joints.max_degs: unknown key" -- fit "$tmp/telemetry.csv"
expect_error fit-choice "--fit" -- fit --fit all "$tmp/telemetry.csv"

[[ $failures == 0 ]] && echo "zenith-calibrate CLI: all checks passed"
exit $((failures > 0))
