"""Loads zenith.dbc with canmatrix and decodes CiA frames written out by hand."""
import logging
import sys

import canmatrix.formats

logging.disable(logging.CRITICAL)  # canmatrix logs about formats it lacks (xls, ldf)


def main(path):
    matrices = canmatrix.formats.loadp(path)
    db = next(iter(matrices.values()))
    failures = []

    def check(what, got, expected):
        if got != expected:
            failures.append(f"{what}: got {got!r}, expected {expected!r}")

    def decode(frame_id, data):
        frame = db.frame_by_id(canmatrix.ArbitrationId(frame_id))
        if frame is None:
            failures.append(f"no frame 0x{frame_id:03X}")
            return None, {}
        return frame, {k: v.raw_value for k, v in frame.decode(bytearray(data)).items()}

    check("message count", len(db.frames), 43)
    check("nodes", sorted(ecu.name for ecu in db.ecus),
          ["ACU", "DRIVE1", "DRIVE2", "DRIVE3", "ENC1", "ENC2", "ENC3", "RCV"])
    for frame in db.frames:
        if not frame.signals:
            failures.append(f"{frame.name} has no signals")
        for s in frame.signals:
            if not s.is_little_endian:
                failures.append(f"{frame.name}.{s.name} is not little-endian")

    frame, values = decode(0x191, [0x39, 0x30, 0x00, 0x00])
    check("0x191 name", frame and frame.name, "ENC1_POSITION")
    check("ENC1_POSITION", values, {"position": 12345})
    check("ENC1_POSITION cycle", frame and frame.cycle_time, 10)
    _, values = decode(0x202, [0x0F, 0x00, 0xFF, 0xFF, 0xFF, 0xFF])
    check("DRIVE2_COMMAND", values, {"controlword": 15, "target_position": -1})
    _, values = decode(0x283, [0xFE, 0xFF, 0xFF, 0xFF, 0x04, 0x03, 0x02, 0x01])
    check("DRIVE3_VELOCITY", values, {"velocity_actual": -2, "following_error": 0x01020304})
    frame, values = decode(0x1A1, [0xB5, 0xDE, 0xD7, 0x11, 0x03, 0x11])
    check("0x1A1 name", frame and frame.name, "RCV_LEVEL")
    check("RCV_LEVEL", values, {"level": -8523, "cn0": 4567, "locked": 1, "level_valid": 1,
                                "interference": 0, "status_reserved": 0, "counter": 17})
    level = frame.signal_by_name("level") if frame else None
    check("RCV_LEVEL level factor", level and float(level.factor), 0.01)
    _, values = decode(0x000, [0x81, 0x03])
    check("NMT", values, {"command": 0x81, "node": 3})
    _, values = decode(0x711, [0x00])
    check("ENC1_HEARTBEAT boot-up", values, {"state": 0})
    _, values = decode(0x601, [0x2B, 0x17, 0x10, 0x00, 0xE8, 0x03, 0x00, 0x00])
    check("DRIVE1_SDO_CLIENT download", values,
          {"ccs": 1, "n": 2, "e": 1, "s": 1, "index": 0x1017, "subindex": 0, "data": 1000})
    _, values = decode(0x581, [0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06])
    check("DRIVE1_SDO_SERVER abort", values,
          {"scs": 4, "index": 0x6060, "subindex": 0, "abort_code": 0x06020000})

    nmt = db.frame_by_id(canmatrix.ArbitrationId(0))
    check("NMT command values", nmt.signal_by_name("command").values.get(129), "reset_node")

    for f in failures:
        print("FAIL", f)
    print(f"canmatrix read {len(db.frames)} messages; {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
