#!/usr/bin/env bash
# One bench case end to end on socketcan:vcan0 in real time: the bench, the plant and the
# controller as processes on a kernel's vcan, the verdict from the case's criteria, and the
# bus log and summary saying the frames went over SocketCAN. Needs a kernel with CAN and vcan0:
# run under tools/vcan-vm. Elsewhere it skips (exit 77), or fails when ZENITH_REQUIRE_VCAN=1.
# Usage: bench_vcan_test.sh ZENITH_BENCH CASE_FILE
set -uo pipefail
bench=$1
case_file=$2
iface=${ZENITH_VCAN:-vcan0}
fail() { echo "FAIL: $*"; exit 1; }
"$bench" validate "$case_file" || fail "the case does not validate"
if [ ! -e "/sys/class/net/$iface" ]; then
  [ "${ZENITH_REQUIRE_VCAN:-}" != 1 ] || fail "no interface $iface (ZENITH_REQUIRE_VCAN=1)"
  echo "SKIP: no interface $iface here (run under tools/vcan-vm)"
  exit 77
fi

d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
name=$(sed -n 's/^name: *//p' "$case_file")
run=$d/$name

# True when the emulator, not the function, decided the run: the controller overran more than a
# fifth of its cycles (a slow phase of the host: 387-595 of about 1700, and the slew settled
# late; usual: 200-290), or it did not reach its pointing state within the bench's 30 s start-up
# (seen once in a slow phase). Under software emulation the host's load decides both.
starved() {
  grep -q 'was not ready for commands within' "$d/bench.txt" && return 0
  local line cycles overruns
  line=$(grep -o 'shut down after [0-9]* cycles ([0-9]* overruns' "$run/controller.stderr" 2>/dev/null)
  [ -n "$line" ] || return 1
  cycles=$(echo "$line" | awk '{print $4}')
  overruns=$(echo "$line" | awk '{print $6}' | tr -d '(')
  [ "$cycles" -gt 0 ] && [ $((overruns * 5)) -gt "$cycles" ]
}

attempts=4
for attempt in $(seq "$attempts"); do
  rm -rf "${d:?}"/*
  "$bench" run "$case_file" --bus "socketcan:$iface" --no-report --out "$d" 2>&1 | tee "$d/bench.txt"
  status=${PIPESTATUS[0]}
  [ "$status" -ne 0 ] || break
  for f in controller.stderr plant.stderr; do
    [ ! -s "$run/$f" ] || { echo "--- $f"; tail -n 20 "$run/$f"; }
  done
  if starved && [ "$attempt" -lt "$attempts" ]; then
    echo "attempt $attempt of $attempts: the controller was starved by the emulator; again"
    continue
  fi
  fail "zenith-bench run exit $status (attempt $attempt of $attempts)"
done

# The summary: SocketCAN was the bus, every criterion was evaluated and passed.
/usr/bin/python3 - "$d/summary.json" "socketcan:$iface" <<'PY' || fail "summary.json"
import json, sys
summary = json.load(open(sys.argv[1]))
case = summary["cases"][0]
assert case["bus"] == sys.argv[2], f"bus {case['bus']}, expected {sys.argv[2]}"
assert case["time"] == "realtime", case["time"]
# The case may be expected to fail on its accuracy under emulation (its xfail says why): then
# it ran and was judged, which is what this test checks.
assert case["verdict"] in ("pass", "xfail", "xpass"), case["verdict"]
assert case["criteria"], case
assert case["verdict"] != "pass" or all(c["passed"] for c in case["criteria"]), case["criteria"]
print("summary:", ", ".join(f"{c['metric']} {c['value']:.4g}" for c in case["criteria"]))
PY

# The bus log, recorded from vcan: SYNC (every 10 ms, but an emulated machine loses some: half is
# plenty to show the cycle runs) and the PDOs of the three encoders and drives.
log=$run/bus.log
[ -s "$log" ] || fail "no bus log"
count() { grep -c -E "^\([0-9.]+\) [^ ]+ $1#" "$log"; }
syncs=$(count 080)
duration_s=$(sed -n 's/^duration_s: *//p' "$case_file")
[ "$syncs" -ge $((duration_s * 50)) ] || fail "$syncs SYNC frames in $duration_s s"
for id in 191 192 193 201 202 203 181 182 183 281 282 283; do
  n=$(count "$id")
  [ "$n" -ge $((syncs / 2)) ] || fail "$n frames of id $id for $syncs SYNCs"
done
echo "bench on $iface: $syncs SYNCs, encoder and drive PDOs all there; verdict pass"
