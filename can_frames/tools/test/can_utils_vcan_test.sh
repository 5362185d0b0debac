#!/usr/bin/env bash
# can-utils and Zenith's tools on a real vcan interface, both ways:
#   1. frames sent by zenith-cansend are seen by candump;
#   2. a log written by `candump -L` replays into Zenith with zenith-canplayer (timing honoured);
#   3. a log written by zenith-candump replays with can-utils' canplayer.
# Needs a kernel with CAN and vcan0 (ZENITH_VCAN): run under tools/vcan-vm. Elsewhere it skips
# (exit 77) with the reason, or fails when ZENITH_REQUIRE_VCAN=1.
# Usage: can_utils_vcan_test.sh BUILD_DIR_OF_can_frames
set -uo pipefail
B=$1
iface=${ZENITH_VCAN:-vcan0}
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
skip() {
  if [ "${ZENITH_REQUIRE_VCAN:-}" = 1 ]; then echo "FAIL (ZENITH_REQUIRE_VCAN=1): $*"; exit 1; fi
  echo "SKIP: $*"
  exit 77
}
[ -e "/sys/class/net/$iface" ] || skip "no interface $iface here (run under tools/vcan-vm)"
for tool in candump cansend canplayer; do
  command -v "$tool" >/dev/null || skip "$tool missing (Debian package can-utils; tools/setup)"
done

d=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$d"; }
trap cleanup EXIT

# Raw sockets bound to the interface, from the kernel's receive lists: a recorder is listening
# once this count has gone up (no sleeps that a slow machine could outrun).
receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c -E "^ +$iface +[0-9A-Fa-f]+ "; }
wait_for_receivers() { # $1: count to reach
  for _ in $(seq 200); do [ "$(receivers)" -ge "$1" ] && return 0; sleep 0.05; done
  return 1
}
# ID#DATA of each line of a candump -L log, in order.
frames_of() { sed -E 's/^\([0-9.]+\) [^ ]+ //' "$1"; }
span_s() { awk 'NR==1{gsub(/[()]/,"",$1);a=$1} {gsub(/[()]/,"",$1);b=$1} END{printf "%.3f", b-a}' "$1"; }

expected="080#01
191#39300000
611#4000600000000000
7FF#
701#05"

# --- 1. zenith-cansend -> candump ------------------------------------------------------------
base=$(receivers)
candump -L -n 5 "$iface" >"$d/candump1.log" 2>"$d/candump1.err" &
dump=$!
pids+=($dump)
wait_for_receivers $((base + 1)) || fail "candump did not start listening on $iface"
"$B/tools/zenith-cansend" "socketcan:$iface" 080#01 191#39300000 611#4000600000000000 7FF# 701#05 ||
  fail "zenith-cansend exit $?"
timeout 20 tail --pid=$dump -f /dev/null || fail "candump did not see 5 frames"
got=$(frames_of "$d/candump1.log")
[ "$got" = "$expected" ] || fail "candump saw: $got; expected: $expected"
grep -qE "^\([0-9]{10}\.[0-9]{6}\) $iface 191#39300000$" "$d/candump1.log" ||
  fail "candump -L line format: $(sed -n 2p "$d/candump1.log")"

# --- 2. candump -L log -> zenith-canplayer ------------------------------------------------------
# A log with gaps of 100 ms, recorded by candump from can-utils' cansend.
base=$(receivers)
candump -L -n 5 "$iface" >"$d/recorded.log" &
dump=$!
pids+=($dump)
wait_for_receivers $((base + 1)) || fail "candump did not start listening (2)"
while read -r f; do cansend "$iface" "$f" || fail "cansend $f"; sleep 0.1; done <<<"$expected"
timeout 20 tail --pid=$dump -f /dev/null || fail "candump did not record 5 frames"
base=$(receivers)
"$B/tools/zenith-candump" "socketcan:$iface" --count 5 --log "$d/replayed.log" 2>"$d/zdump2.err" &
zdump=$!
pids+=($zdump)
wait_for_receivers $((base + 1)) || fail "zenith-candump did not start listening"
"$B/tools/zenith-canplayer" "socketcan:$iface" "$d/recorded.log" || fail "zenith-canplayer exit $?"
timeout 20 tail --pid=$zdump -f /dev/null || fail "zenith-candump did not see 5 frames"
got=$(frames_of "$d/replayed.log")
[ "$got" = "$expected" ] || fail "zenith-canplayer replayed: $got; expected: $expected"
recorded=$(span_s "$d/recorded.log")
replayed=$(span_s "$d/replayed.log")
# Absolute deadlines: the replay never runs ahead, and keeps the spacing to within 50 ms.
awk -v a="$recorded" -v b="$replayed" 'BEGIN{exit !(b >= a - 0.005 && b <= a + 0.05)}' ||
  fail "replay spans $replayed s; the recording $recorded s"

# --- 3. zenith-candump log -> canplayer ---------------------------------------------------------
base=$(receivers)
candump -L -n 5 "$iface" >"$d/candump3.log" &
dump=$!
pids+=($dump)
wait_for_receivers $((base + 1)) || fail "candump did not start listening (3)"
canplayer -I "$d/replayed.log" || fail "canplayer exit $? on zenith-candump's log"
timeout 20 tail --pid=$dump -f /dev/null || fail "candump did not see canplayer's 5 frames"
got=$(frames_of "$d/candump3.log")
[ "$got" = "$expected" ] || fail "canplayer replayed: $got; expected: $expected"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "can-utils interoperate with Zenith on $iface: candump sees zenith-cansend; zenith-canplayer replays candump -L (span $recorded s -> $replayed s); canplayer replays zenith-candump"
