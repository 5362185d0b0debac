#!/usr/bin/env python3
# A candump -L log of Zenith's bus at 90 % load for measuring replay and import on large logs
# (docs/PERFORMANCE.md, "Reading logs"): per 10 ms cycle the SYNC, the drives' TPDO1 and TPDO2,
# the encoders' positions, the controller's RPDO1s, and 55 frames of a flooding node (0x7F0).
#   make_bus_log.py SECONDS OUT.log      (3600 s: 1.10 GB, 24.5 million lines)
import sys
seconds = int(sys.argv[1]); out = open(sys.argv[2], 'w', buffering=1 << 22)
t0 = 1_700_000_000_000_000  # us
for k in range(seconds * 100):
    t = t0 + k * 10_000
    s, us = divmod(t, 1_000_000)
    lines = [f"({s}.{us:06d}) can0 080#{k % 240 + 1:02X}\n"]
    for leg in (1, 2, 3):
        u = us + 200 + leg
        lines.append(f"({s}.{u:06d}) can0 18{leg}#3702{k & 0xFFFF:04X}0000\n")
    for leg in (1, 2, 3):
        u = us + 300 + leg
        lines.append(f"({s}.{u:06d}) can0 28{leg}#6400000002000000\n")
    for leg in (1, 2, 3):
        u = us + 400 + leg
        lines.append(f"({s}.{u:06d}) can0 19{leg}#{(12345 + k) & 0xFFFF:04X}0000\n")
    for leg in (1, 2, 3):
        u = us + 2000 + leg
        lines.append(f"({s}.{u:06d}) can0 20{leg}#0F00{k & 0xFFFF:04X}0000\n")
    for f in range(55):
        u = us + 2100 + f * 140
        lines.append(f"({s}.{u:06d}) can0 7F0#DEADBEEFDEADBEEF\n")
    out.write(''.join(lines))
out.close()
