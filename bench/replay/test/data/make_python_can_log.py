#!/usr/bin/python3
"""Writes a short controller run with python-can's CanutilsLogWriter (candump -L format).

  make_python_can_log.py OUT.log

python_can_canutils.log next to this script is its output (python-can 4.1.0, Debian 12), read by
bench/replay/test/python_can_log_test.cpp; the test also runs this script when python-can is
installed, to follow the writer as it changes. Exit 77 when python-can is missing.

The run: NMT start, a heartbeat (operational) from each of the six nodes, then 5 cycles of SYNC (counter 1..5), each drive's
TPDO1, each encoder's TPDO1, the three RPDO1s (controlword 0x000F, target 1000 k + 100 leg);
an unknown 0x7E5 and an error frame in cycle 2.
"""

import struct
import sys

try:
    import can
except ImportError as e:
    print(f"SKIP: python-can is not installed for {sys.executable} ({e})")
    sys.exit(77)

T0 = 1_700_000_000.0
CYCLE = 0.01


def msg(t, can_id, data, is_rx=True, **kw):
    return can.Message(timestamp=T0 + t, arbitration_id=can_id, is_extended_id=False,
                       data=data, channel="can0", is_rx=is_rx, **kw)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    messages = [msg(0.0, 0x000, [0x01, 0x00], is_rx=False)]
    for node in (1, 2, 3, 0x11, 0x12, 0x13):
        messages.append(msg(0.001, 0x700 + node, [0x05]))
    for k in range(5):
        t = 0.005 + k * CYCLE
        messages.append(msg(t, 0x080, [k + 1], is_rx=False))
        for leg in (1, 2, 3):
            messages.append(msg(t + 0.0002 + leg * 1e-5, 0x180 + leg,
                                struct.pack("<Hi", 0x0237, 1000 * k)))
        for leg in (1, 2, 3):
            messages.append(msg(t + 0.0004 + leg * 1e-5, 0x190 + leg,
                                struct.pack("<I", 100 * k + leg)))
        if k == 2:
            messages.append(msg(t + 0.001, 0x7E5, [0x04, 0, 0, 0, 0, 0, 0, 0]))
            messages.append(can.Message(timestamp=T0 + t + 0.0011, is_error_frame=True,
                                        channel="can0"))
        for leg in (1, 2, 3):
            messages.append(msg(t + 0.002 + leg * 1e-5, 0x200 + leg,
                                struct.pack("<Hi", 0x000F, 1000 * k + 100 * leg), is_rx=False))
    writer = can.CanutilsLogWriter(sys.argv[1], channel="can0")
    for m in messages:
        writer.on_message_received(m)
    writer.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
