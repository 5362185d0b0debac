#!/usr/bin/python3
"""Interoperability of Zenith's candump logs with python-can's canutils reader and writer.

  python_can_interop_test.py LOG_INTEROP_TOOL WORK_DIR

1. Zenith -> python-can: frames written by LogWriter (through log_interop_tool) are read with
   can.CanutilsLogReader; ids, flags, data, channels and timestamps must match.
2. python-can -> Zenith: messages written with can.CanutilsLogWriter (with its quirks: "%f"
   times, " R"/" T" suffixes, error frames as "20000080#" without data, remote frames without
   a length, CAN FD as "##") are read with LogReader; everything classic must come back, the
   FD line must be reported as malformed with its line number.

Exit 0 on success, 1 on a mismatch, 77 (CTest SKIP_RETURN_CODE) when python-can is missing.
"""

import os
import subprocess
import sys

try:
    import can
except ImportError as e:
    print(f"SKIP: python-can is not installed for {sys.executable} ({e}); "
          "install Debian's python3-can")
    sys.exit(77)

FLAG_RTR, FLAG_EXTENDED, FLAG_ERROR = 0x1, 0x2, 0x4
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def zenith_to_python_can(tool, work_dir):
    # (t_ns, iface, id, flags, len, data): every classic form, sub-microsecond times.
    frames = [
        (1_700_000_000_123_456_789, "can0", 0x185, 0, 4, bytes([0x45, 0x23, 0x01, 0x00])),
        (1_700_000_000_200_000_000, "can0", 0x080, 0, 0, b""),
        (1_700_000_000_300_000_001, "vcan1", 0x1ABCDEF0, FLAG_EXTENDED, 8, bytes(range(8))),
        (1_700_000_000_400_000_000, "can0", 0x605, FLAG_RTR, 4, b""),
        (1_700_000_000_500_000_000, "can0", 0x123, FLAG_RTR, 0, b""),
        (1_700_000_000_600_000_000, "can0", 0x00000042, FLAG_EXTENDED | FLAG_RTR, 8, b""),
        (1_700_000_000_700_000_000, "can0", 0x080, FLAG_ERROR, 8, bytes(8)),  # bus error
        (1_700_000_000_999_999_999, "can0", 0x7FF, 0, 8, bytes([0xFF] * 8)),
        (5_000, "can0", 0x701, 0, 1, bytes([0x05])),  # python-can would read back 0.000005
    ]
    spec_path = os.path.join(work_dir, "zenith_frames.spec")
    log_path = os.path.join(work_dir, "zenith_written.log")
    with open(spec_path, "w") as spec:
        for t_ns, iface, can_id, flags, length, data in frames:
            spec.write(f"{t_ns} {iface} {can_id:X} {flags} {length} {data.hex() or '-'}\n")
    subprocess.run([tool, "write", spec_path, log_path], check=True)

    messages = list(can.CanutilsLogReader(log_path))
    check(len(messages) == len(frames), f"python-can read {len(messages)} of {len(frames)} frames")
    for (t_ns, iface, can_id, flags, length, data), msg in zip(frames, messages):
        where = f"zenith->python-can {can_id:X}: "
        expected_s = (t_ns // 1000) / 1e6  # written with microseconds, truncated
        check(abs(msg.timestamp - expected_s) < 1e-7,
              where + f"timestamp {msg.timestamp!r} != {expected_s!r}")
        if flags & FLAG_ERROR:
            # python-can keeps neither channel nor details of an error frame, only the fact.
            check(msg.is_error_frame, where + "not read as an error frame")
            continue
        check(msg.channel == iface, where + f"channel {msg.channel!r} != {iface!r}")
        check(msg.arbitration_id == can_id, where + f"id {msg.arbitration_id:X}")
        check(msg.is_extended_id == bool(flags & FLAG_EXTENDED), where + "extended flag")
        check(msg.is_remote_frame == bool(flags & FLAG_RTR), where + "remote flag")
        check(not msg.is_error_frame, where + "read as an error frame")
        check(msg.dlc == length, where + f"dlc {msg.dlc} != {length}")
        check(bytes(msg.data) == data, where + f"data {bytes(msg.data).hex()} != {data.hex()}")


def python_can_to_zenith(tool, work_dir):
    log_path = os.path.join(work_dir, "python_can_written.log")
    messages = [
        can.Message(timestamp=1_700_000_000.123456, arbitration_id=0x185, is_extended_id=False,
                    data=[0x45, 0x23, 0x01, 0x00], channel="can0"),
        can.Message(timestamp=1_700_000_000.25, arbitration_id=0x1ABCDEF0, is_extended_id=True,
                    data=list(range(8)), channel=1, is_rx=False),
        can.Message(timestamp=1_700_000_000.5, arbitration_id=0x605, is_extended_id=False,
                    is_remote_frame=True, dlc=4, channel="vcan2"),
        can.Message(timestamp=1_700_000_000.75, is_error_frame=True, channel="can0"),
        can.Message(timestamp=1_700_000_001.0, arbitration_id=0x123, is_extended_id=False,
                    is_fd=True, data=list(range(12)), channel="can0"),
        can.Message(timestamp=1_700_000_001.000001, arbitration_id=0x042, is_extended_id=False,
                    data=[], channel=None),
    ]
    writer = can.CanutilsLogWriter(log_path, channel="vcan0")
    for msg in messages:
        writer.on_message_received(msg)
    writer.stop()
    with open(log_path) as f:
        written = f.read().splitlines()
    print("python-can wrote:\n  " + "\n  ".join(written))

    out = subprocess.run([tool, "read", log_path], check=True, capture_output=True, text=True)
    records, errors, summary = {}, {}, None
    for line in out.stdout.splitlines():
        kind, rest = line.split(" ", 1)
        if kind == "record":
            number, t_ns, iface, can_id, flags, length, data, direction = rest.split(" ")
            records[int(number)] = (int(t_ns), iface, int(can_id, 16), int(flags), int(length),
                                    b"" if data == "-" else bytes.fromhex(data), direction)
        elif kind == "error":
            number, message = rest.split(" ", 1)
            errors[int(number)] = message
        elif kind == "summary":
            summary = tuple(int(x) for x in rest.split(" "))

    def exact_ns(line_number):
        # The timestamp exactly as written: "(%f)" -> integer microseconds -> ns.
        stamp = written[line_number - 1].split(" ")[0].strip("()")
        seconds, micros = stamp.split(".")
        return int(seconds) * 1_000_000_000 + int(micros) * 1_000

    expected = {
        1: (exact_ns(1), "can0", 0x185, 0, 4, bytes([0x45, 0x23, 0x01, 0x00]), "R"),
        2: (exact_ns(2), "can1", 0x1ABCDEF0, FLAG_EXTENDED, 8, bytes(range(8)), "T"),
        # python-can writes remote frames as "R" without the length: it comes back as 0.
        3: (exact_ns(3), "vcan2", 0x605, FLAG_RTR, 0, b"", "R"),
        # ... and error frames as "20000080#" without data or direction.
        4: (exact_ns(4), "can0", 0x80, FLAG_ERROR, 0, b"", "U"),
        6: (exact_ns(6), "vcan0", 0x042, 0, 0, b"", "R"),
    }
    check(records == expected, f"python-can->zenith records:\n  got      {records}\n"
                               f"  expected {expected}")
    check(set(errors) == {5} and "CAN FD" in errors.get(5, ""),
          f"python-can->zenith: expected the FD frame on line 5 reported, got {errors}")
    check(summary == (5, 1, 0), f"python-can->zenith summary {summary} != (5, 1, 0)")
    check(exact_ns(6) == 1_700_000_001_000_001_000, f"line 6 time {exact_ns(6)}")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    tool, work_dir = sys.argv[1], sys.argv[2]
    os.makedirs(work_dir, exist_ok=True)
    print(f"python-can {can.__version__} from {os.path.dirname(can.__file__)}")
    zenith_to_python_can(tool, work_dir)
    python_can_to_zenith(tool, work_dir)
    for failure in failures:
        print("FAIL:", failure)
    if not failures:
        print("OK: Zenith and python-can read each other's candump logs")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
