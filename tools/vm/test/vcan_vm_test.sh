#!/usr/bin/env bash
# tools/vcan-vm itself: the command's output and exit status come back; the output folder is
# shared and the rest of the host's root is not written; vcan0 is up and lo is the only other
# interface (no network device: nothing leaves the machine); a timeout stops the VM (124); bad
# options are refused (125). Skips (77) where the VM cannot run (tools/vcan-vm --check).
# Usage: vcan_vm_test.sh
set -uo pipefail
vm=$(cd "$(dirname "$0")/../../.." && pwd)/tools/vcan-vm
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
why=$("$vm" --check)
case $? in
  0) ;;
  1) echo "SKIP: $why"; exit 77 ;;
  *) echo "FAIL: $vm --check: $why"; exit 1 ;;
esac

d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
mkdir "$d/out"
probe=$d/written-outside-the-output-folder
"$vm" --out "$d/out" --timeout 300 bash -c '
  echo "kernel $(uname -r)"
  echo "interfaces $(ls /sys/class/net | sort | tr "\n" " ")"
  echo "vcan0 $(cat /sys/class/net/vcan0/operstate) $(cat /sys/class/net/vcan0/type)"
  echo "from the guest" >"$VCAN_VM_OUT/result.txt"
  echo "not for the host" >"$1"
  echo "cwd $PWD"
  exit 7' vcan-vm-test "$probe" >"$d/stdout.txt" 2>"$d/stderr.txt"
status=$?
[ "$status" -eq 7 ] || fail "exit status $status, expected the command's 7: $(cat "$d/stderr.txt")"
grep -q "^kernel [0-9]" "$d/stdout.txt" || fail "no output passed through: $(cat "$d/stdout.txt")"
grep -qx "interfaces lo vcan0 " "$d/stdout.txt" || fail "$(grep interfaces "$d/stdout.txt"): expected lo and vcan0 only"
# operstate of a vcan is "unknown" when up (no carrier); type 280 is ARPHRD_CAN.
grep -qx "vcan0 unknown 280" "$d/stdout.txt" || fail "vcan0 not a raised CAN device: $(grep vcan0 "$d/stdout.txt")"
grep -qx "cwd $PWD" "$d/stdout.txt" || fail "the command ran in $(grep cwd "$d/stdout.txt"), not $PWD"
[ "$(cat "$d/out/result.txt" 2>/dev/null)" = "from the guest" ] || fail "the output folder did not come back"
[ ! -e "$probe" ] || fail "the guest wrote $probe on the host's root"

start_s=$(date +%s)
"$vm" --timeout 10 sleep 600 >/dev/null 2>"$d/timeout.txt"
status=$?
[ "$status" -eq 124 ] || fail "timeout: exit $status, expected 124"
[ $(($(date +%s) - start_s)) -lt 120 ] || fail "the timeout did not stop the VM promptly"
grep -q "timed out after 10 s" "$d/timeout.txt" || fail "timeout message: $(cat "$d/timeout.txt")"

"$vm" --cpus zero true 2>"$d/bad.txt"
status=$?
[ "$status" -eq 125 ] || fail "bad --cpus: exit $status, expected 125"
grep -q "is not a positive number" "$d/bad.txt" || fail "bad --cpus message: $(cat "$d/bad.txt")"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "tools/vcan-vm: status, output, output folder, read-only host, vcan0, timeout and bad options as documented"
