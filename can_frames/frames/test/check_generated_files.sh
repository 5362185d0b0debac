#!/usr/bin/env bash
# The committed DBC file and frame reference must be exactly what zenith-canframes writes now.
# Usage: check_generated_files.sh GENERATOR SOURCE_DIR
set -euo pipefail
generator=$1
source_dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$generator" --dbc "$tmp/zenith.dbc" --doc "$tmp/can-frames.md"

status=0
for pair in "can_frames/zenith.dbc:zenith.dbc" "docs/can-frames.md:can-frames.md"; do
  committed=$source_dir/${pair%%:*}
  fresh=$tmp/${pair##*:}
  if [ ! -f "$committed" ]; then
    echo "missing: ${pair%%:*}"
    status=1
  elif ! cmp -s "$committed" "$fresh"; then
    echo "out of date: ${pair%%:*} differs from what the frame table gives:"
    diff -u "$committed" "$fresh" | head -40 || true
    status=1
  fi
done
if [ $status -ne 0 ]; then
  echo
  echo "Regenerate from the repository root ($source_dir) with:"
  echo "  $generator --dbc can_frames/zenith.dbc --doc docs/can-frames.md"
fi
exit $status
