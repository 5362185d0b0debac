#!/usr/bin/env bash
# End-to-end checks of the zenith-kin command line: JSON shape, agreement between the
# controller IK, the plant FK and the estimator, and exit status 2 with a message on bad input.
# Usage: cli_test.sh PATH/TO/zenith-kin PLANT_EXAMPLE_YAML
set -uo pipefail
kin=$1
example=$2
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_json NAME PYTHON_ASSERTION -- ARGS...: runs zenith-kin ARGS --json, checks exit 0,
# exactly one JSON object on stdout, and the assertion over it (bound to `o`).
expect_json() {
  local name=$1 check=$2
  shift 3
  if ! "$kin" "$@" --json >"$tmp/out" 2>"$tmp/err"; then
    fail "$name: exit status $? ($(cat "$tmp/err"))"
    return
  fi
  /usr/bin/python3 - "$tmp/out" "$check" <<'PY' || fail "$name: $(cat "$tmp/out")"
import json, sys
text = open(sys.argv[1]).read()
lines = [l for l in text.splitlines() if l.strip()]
assert len(lines) == 1, f"expected one line, got {len(lines)}"
o = json.loads(lines[0])
assert isinstance(o, dict)
assert eval(sys.argv[2]), sys.argv[2]
PY
}

# expect_bad NAME PATTERN -- ARGS...: exit status 2, stderr matching PATTERN, nothing on stdout.
expect_bad() {
  local name=$1 pattern=$2
  shift 3
  "$kin" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq 2 ] || fail "$name: exit status $rc, expected 2"
  grep -qE "$pattern" "$tmp/err" || fail "$name: stderr '$(cat "$tmp/err")' lacks /$pattern/"
  [ ! -s "$tmp/out" ] || fail "$name: printed on stdout: $(cat "$tmp/out")"
}

expect_json geometry 'set(o) == {"hinge_radius_m","link_length_m","platform_separation_m"} and o["link_length_m"] > 0' -- geometry
expect_json ik-home 'len(o["alpha_deg"]) == 3 and max(abs(a - o["alpha_deg"][0]) for a in o["alpha_deg"]) < 1e-9' -- ik 0 90
expect_json estimate-home 'abs(o["el_deg"] - 90) < 1e-9 and o["az_deg"] == 0' -- estimate 8.6269 8.6269 8.6269
expect_json fk-home 'abs(o["el_deg"] - 90) < 1e-3 and len(o["beta_deg"]) == 3' -- fk 8.6269 8.6269 8.6269

# The round trip across both implementations: ik → fk gives the commanded pointing back, and
# estimate on fk's β agrees.
alpha=$("$kin" ik 123.4 37.5 --json | /usr/bin/python3 -c 'import json,sys; print(*json.load(sys.stdin)["alpha_deg"])')
expect_json ik-fk-roundtrip 'abs(o["az_deg"] - 123.4) < 1e-7 and abs(o["el_deg"] - 37.5) < 1e-7' -- fk $alpha
beta=$("$kin" fk $alpha --json | /usr/bin/python3 -c 'import json,sys; print(*json.load(sys.stdin)["beta_deg"])')
expect_json fk-estimate 'abs(o["az_deg"] - 123.4) < 1e-7 and abs(o["el_deg"] - 37.5) < 1e-7' -- estimate $beta
expect_json negative-angles 'len(o["alpha_deg"]) == 3' -- ik -10 45

# A plant file with errors moves the true pointing away from the nominal one.
expect_json fk-with-errors 'abs(o["el_deg"] - 37.5) > 1e-4' -- fk $alpha --plant "$example"

expect_bad ik-below-limit 'below the elevation limit' -- ik 0 5
expect_bad ik-not-a-number 'EL_DEG' -- ik 0 abc
expect_bad ik-out-of-range 'outside \[-90, 90\]' -- ik 0 95
expect_bad estimate-two-args 'B' -- estimate 1 2
expect_bad estimate-nonphysical 'unreachable|degenerate' -- estimate -150 -150 -150
expect_bad fk-missing-file 'no-such-file.yaml' -- fk 1 2 3 --plant "$tmp/no-such-file.yaml"
printf 'geometry:\n  link_length_m: abc\n' >"$tmp/bad.yaml"
expect_bad fk-bad-file 'bad.yaml:2: geometry.link_length_m' -- fk 1 2 3 --plant "$tmp/bad.yaml"
expect_bad no-command 'required|subcommand' --

if [ "$failures" -ne 0 ]; then
  echo "zenith-kin CLI: $failures failure(s)"
  exit 1
fi
echo "zenith-kin CLI: all checks passed"
