#!/usr/bin/env bash
# Reads zenith.dbc with an independent DBC reader, python3-canmatrix, and decodes frames written
# out by hand. Exits 77 (CTest: skipped) when no python3 with canmatrix is found.
# Usage: check_dbc_external.sh DBC_FILE
set -euo pipefail
dbc=$1
here=$(dirname "$0")
for python in python3 /usr/bin/python3; do
  if command -v "$python" >/dev/null 2>&1 && "$python" -c 'import canmatrix' >/dev/null 2>&1; then
    exec "$python" -W ignore "$here/check_dbc_external.py" "$dbc"
  fi
done
echo "skipped: no python3 with canmatrix (Debian package python3-canmatrix)"
exit 77
