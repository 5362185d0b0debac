#!/usr/bin/env bash
# The bench judges the controller with none of its code: no bench source includes controller/
# (the DDS contract is tools/dds/contract/; the tests that play the two against each other on
# purpose are tools/crosscheck/), no bench target links a controller library, and zenith-bench's
# binary holds none of the controller's symbols.
# Usage: controller_independence_test.sh SOURCE_DIR ZENITH_BENCH
set -euo pipefail
src=$1
bench_binary=$2
status=0

includes=$(grep -rn --include='*.cpp' --include='*.hpp' '#include "controller/' "$src/bench" || true)
if [ -n "$includes" ]; then
  echo "bench sources include the controller's code:"
  echo "$includes"
  status=1
fi

# Controller libraries are zenith_controller_*, zenith_acu and zenith_acu_*.
links=$(grep -rn --include=CMakeLists.txt -E 'zenith_(controller_[a-z_]+|acu(_[a-z_]+)?)\b' \
  "$src/bench" || true)
if [ -n "$links" ]; then
  echo "bench targets link controller libraries:"
  echo "$links"
  status=1
fi

# zenith::ctl is the controller's namespace; the contract is C (IDL) plus constants.
symbols=$(nm -C "$bench_binary" | grep -E ' [TtWw] zenith::ctl::' | head -5 || true)
if [ -n "$symbols" ]; then
  echo "$bench_binary holds controller code:"
  echo "$symbols"
  status=1
fi

[ "$status" -eq 0 ] && echo "the bench holds none of the controller's code"
exit "$status"
