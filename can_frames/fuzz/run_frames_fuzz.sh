#!/usr/bin/env bash
# Builds the frames fuzz target with clang and libFuzzer (the project builds with g++, which has
# no libFuzzer) and runs it. Exits non-zero on any crash, sanitizer report or broken invariant;
# the crashing input is left in OUTDIR as crash-*.
# Usage: run_frames_fuzz.sh OUTDIR SECONDS
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 OUTDIR SECONDS" >&2
  exit 2
fi
outdir=$1
seconds=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cxx=${CXX_FUZZ:-clang++}
flags=(-std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root")

mkdir -p "$outdir/obj" "$outdir/corpus"
# The frames library less what the fuzzer does not reach: the generator and the file writers.
sources=("$here/frames_fuzz.cpp")
for f in "$root"/can_frames/frames/*.cpp; do
  case $(basename "$f") in
    *_main.cpp | *_writer.cpp | bus_messages.cpp) ;;
    *) sources+=("$f") ;;
  esac
done

# Incremental: an object is rebuilt when its source, any header or this script is newer.
binary=$outdir/frames_fuzz
newest_header=$(ls -t "$root"/can_frames/frames/*.hpp "$root"/can_frames/bus/can_frame.hpp "$0" |
                head -1)
start=$(date +%s)
pids=()
objects=()
for src in "${sources[@]}"; do
  obj=$outdir/obj/$(basename "${src%.cpp}").o
  objects+=("$obj")
  if [ -f "$obj" ] && [ "$obj" -nt "$src" ] && [ "$obj" -nt "$newest_header" ]; then continue; fi
  "$cxx" "${flags[@]}" -c "$src" -o "$obj" &
  pids+=($!)
  if [ ${#pids[@]} -ge "$(nproc)" ]; then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid"; done
if [ ${#pids[@]} -gt 0 ] || [ ! -x "$binary" ] || [ "$binary" -ot "$newest_header" ] ||
   [ -n "$(find "$outdir/obj" -name '*.o' -newer "$binary" 2>/dev/null)" ]; then
  "$cxx" "${flags[@]}" "${objects[@]}" -lfmt -o "$binary"
  echo "fuzz: built $binary in $(( $(date +%s) - start )) s"
fi

# Seeds: one valid frame of each kind (id lo, id hi, flags, len, data).
seed() { printf "$2" > "$outdir/corpus/seed-$1"; }
seed nmt '\x00\x00\x00\x02\x01\x00'
seed sync '\x80\x00\x00\x01\x05'
seed emcy '\x81\x00\x00\x08\x11\x86\x20\x01\x02\x03\x04\x05'
seed heartbeat '\x11\x07\x00\x01\x05'
seed sdo-download '\x01\x06\x00\x08\x2b\x17\x10\x00\xe8\x03\x00\x00'
seed sdo-upload '\x11\x06\x00\x08\x40\x01\x60\x00\x00\x00\x00\x00'
seed sdo-response '\x91\x05\x00\x08\x43\x01\x60\x00\x00\x00\x01\x00'
seed sdo-abort '\x81\x05\x00\x08\x80\x60\x60\x00\x00\x00\x02\x06'
seed encoder '\x91\x01\x00\x04\x39\x30\x00\x00'
seed drive-command '\x01\x02\x00\x06\x0f\x00\x00\x00\x04\x00'
seed drive-status '\x81\x01\x00\x06\x37\x02\x00\x00\x10\x00'
seed drive-velocity '\x81\x02\x00\x08\xfe\xff\xff\xff\x04\x03\x02\x01'

log=$outdir/fuzz.log
set +e
"$binary" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$outdir/" "$outdir/corpus" >"$log" 2>&1
status=$?
set -e
grep -E '^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::new_units_added)' \
  "$log" || true
grep -E 'cov: [0-9]+' "$log" | tail -1 || true
if [ $status -ne 0 ]; then
  echo "fuzz: FAILED (exit $status); the log is $log, the input $outdir/crash-*"
  tail -40 "$log"
  exit 1
fi
echo "fuzz: no crash in $seconds s"
