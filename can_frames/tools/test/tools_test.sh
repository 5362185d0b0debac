#!/usr/bin/env bash
# End-to-end checks of zenith-candump, zenith-cansend and zenith-canplayer on the built-in bus,
# in real time and in virtual time, and python-can reading what zenith-candump logged.
# Usage: tools_test.sh BUILD_DIR_OF_can_frames
set -uo pipefail
B=$1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
d=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$d"; }
trap cleanup EXIT

wait_for_socket() { for _ in $(seq 100); do [ -S "$1" ] && return 0; sleep 0.05; done; return 1; }

# --- real time: dump, send, decode, log ---------------------------------------------------
"$B/sim/zenith-canbus" --socket "$d/rt.sock" 2>/dev/null & pids+=($!)
wait_for_socket "$d/rt.sock" || fail "daemon did not start"
"$B/tools/zenith-candump" "sim:$d/rt.sock" --count 5 --decode --log "$d/out.log" >"$d/dump.txt" 2>"$d/dump.err" &
dump=$!
sleep 0.3
"$B/tools/zenith-cansend" "sim:$d/rt.sock" 080#01 191#39300000 1A1#B5DED7110311 611#4000600000000000 701#05 || fail "cansend exit $?"
wait $dump || fail "candump exit $?"
[ "$(wc -l <"$d/out.log")" -eq 5 ] || fail "log has $(wc -l <"$d/out.log") lines, expected 5"
grep -q "SYNC counter=1" "$d/dump.txt" || fail "decode lacks SYNC: $(cat "$d/dump.txt")"
grep -q "ENC1_POSITION position=12345" "$d/dump.txt" || fail "decode lacks ENC1_POSITION"
grep -q "RCV_LEVEL level=-85.23 dBm cn0=45.67 dB-Hz locked=1 level_valid=1 interference=0 counter=17" \
  "$d/dump.txt" || fail "decode lacks RCV_LEVEL: $(cat "$d/dump.txt")"
grep -qE '^\([0-9]{10}\.[0-9]{6}\) sim0 191#39300000$' "$d/out.log" || fail "log line format: $(sed -n 2p "$d/out.log")"

# python-can reads the log.
/usr/bin/python3 - "$d/out.log" <<'PY' || fail "python-can could not read the log"
import sys, can
msgs = list(can.CanutilsLogReader(sys.argv[1]))
assert [m.arbitration_id for m in msgs] == [0x080, 0x191, 0x1A1, 0x611, 0x701], msgs
assert bytes(msgs[1].data) == bytes.fromhex("39300000")
PY

# Bad input: exit 2 with a message naming what is wrong.
"$B/tools/zenith-cansend" "sim:$d/rt.sock" 12#zz 2>"$d/err.txt"
[ $? -eq 2 ] || fail "cansend bad frame: expected exit 2"
grep -q "expected 3 hex digits" "$d/err.txt" || fail "cansend message: $(cat "$d/err.txt")"
"$B/tools/zenith-canplayer" "sim:$d/rt.sock" "$d/no-such.log" 2>"$d/err.txt"
[ $? -eq 2 ] || fail "canplayer missing file: expected exit 2"
"$B/tools/zenith-candump" "sim:$d/nothing.sock" 2>"$d/err.txt"
[ $? -eq 2 ] || fail "candump without a bus: expected exit 2"
grep -q "no built-in bus running there" "$d/err.txt" || fail "candump message: $(cat "$d/err.txt")"

# --- virtual time: canplayer keeps the recorded timing exactly -----------------------------
"$B/sim/zenith-canbus" --socket "$d/vt.sock" --virtual-time 2>/dev/null & pids+=($!)
wait_for_socket "$d/vt.sock" || fail "virtual daemon did not start"
printf '(1700000000.000000) can0 080#01\nnot a log line\n(1700000000.010000) can0 080#02\n(1700000000.025000) can0 191#00\n' >"$d/in.log"
"$B/tools/zenith-candump" "sim:$d/vt.sock" --count 3 --log "$d/vt.log" >/dev/null 2>&1 &
dump=$!
sleep 0.3
# canplayer is the only participant: virtual time starts when it has joined.
"$B/sim/zenith-canbus-ctl" --socket "$d/vt.sock" start 1 2>/dev/null
"$B/tools/zenith-canplayer" "sim:$d/vt.sock" "$d/in.log" 2>"$d/play.err" || fail "canplayer exit $?"
grep -q "in.log:2:" "$d/play.err" || fail "malformed line not reported with its number: $(cat "$d/play.err")"
wait $dump || fail "candump (virtual) exit $?"
/usr/bin/python3 - "$d/vt.log" <<'PY' || fail "virtual-time spacing: $(cat "$d/vt.log")"
import sys
ts = [line.split(")")[0].strip("(") for line in open(sys.argv[1])]
sec = [int(t.split(".")[0]) * 10**6 + int(t.split(".")[1]) for t in ts]
gaps = [b - a for a, b in zip(sec, sec[1:])]
# Sent exactly 10 ms and 15 ms apart; logged at the end of transmission, so the gaps differ from
# those by the frames' different bit times (a few µs), never by scheduling noise.
assert abs(gaps[0] - 10000) <= 5 and abs(gaps[1] - 15000) <= 5, gaps
assert sec[0] < 100, sec  # the first frame went out at t = 0 plus its own wire time
PY

if [ "$failures" -ne 0 ]; then
  echo "can tools: $failures failure(s)"
  exit 1
fi
echo "can tools: all checks passed"
