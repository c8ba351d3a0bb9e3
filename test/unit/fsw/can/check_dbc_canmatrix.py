#!/usr/bin/python3
"""CAN-01, second route: docs/can/spinhold.dbc read by canmatrix (Debian python3-canmatrix)
must say what the C++ tables say (as printed by dump_dictionary). CAN-12: frames the C++
codec encoded, decoded by canmatrix from the DBC, give the values the C++ decoder gives, and
the values encoded within half a step.
Usage: check_dbc_canmatrix.py DBC DUMP_EXECUTABLE"""
import math
import subprocess
import sys
import warnings

warnings.simplefilter("ignore")
try:
    import canmatrix.formats
except ImportError:
    sys.exit("check_dbc_canmatrix: python3-canmatrix is missing "
             "(toolchain/bootstrap-deps.sh core installs it)")


def close(a, b):
    return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-15)


def main():
    dbc, dumper = sys.argv[1], sys.argv[2]
    db = list(canmatrix.formats.loadp(dbc).values())[0]
    frames = {f.arbitration_id.id: f for f in db.frames}
    errors = []
    out = subprocess.run([dumper], check=True, capture_output=True, text=True).stdout
    frame = None
    seen = set()
    idx = 0
    decoded = None
    frames_checked = 0
    for line in out.splitlines():
        col = line.split("\t")
        if col[0] == "F":
            frame = frames.get(int(col[1]))
            decoded = frame.decode(bytes.fromhex(col[2])) if frame is not None else None
            frames_checked += 1
        elif col[0] == "V" and decoded is not None:
            s = frame.signal_by_name(col[1])
            phys = float(decoded[col[1]].phys_value)
            given, cpp = float(col[2]), float(col[3])
            if not math.isclose(phys, cpp, rel_tol=1e-12, abs_tol=1e-9 * float(s.factor)):
                errors.append(f"{frame.name}.{col[1]}: {col[2]} encoded: canmatrix decodes {phys}, "
                              f"C++ {cpp}")
            if abs(phys - given) > 0.5 * float(s.factor) * (1 + 1e-9):
                errors.append(f"{frame.name}.{col[1]}: {given} encoded, canmatrix decodes {phys} "
                              f"(more than half a step off)")
        elif col[0] == "M":
            mid = int(col[1])
            frame = frames.get(mid)
            seen.add(mid)
            idx = 0
            if frame is None:
                errors.append(f"message 0x{mid:x} {col[2]} missing from the DBC")
                continue
            want = {"name": col[2], "size": int(col[3]), "fd": col[4] == "1",
                    "sender": [col[5]], "cycle": int(col[7]),
                    "data_id": int(col[8]), "e2e_bits": int(col[9])}
            got = {"name": frame.name, "size": frame.size, "fd": bool(frame.is_fd),
                   "sender": list(frame.transmitters),
                   "cycle": int(frame.attributes.get("GenMsgCycleTime", -1)),
                   "data_id": int(frame.attributes.get("E2E_DataID", -1)),
                   "e2e_bits": int(frame.attributes.get("E2E_DataLength", -1))}
            for k in want:
                if want[k] != got[k]:
                    errors.append(f"{col[2]}: {k} C++ {want[k]!r} DBC {got[k]!r}")
            receivers = col[6].split(",")
        elif col[0] == "S" and frame is not None:
            if idx >= len(frame.signals):
                errors.append(f"{frame.name}: signal {col[1]} missing from the DBC")
                continue
            s = frame.signals[idx]
            idx += 1
            checks = [("name", col[1], s.name), ("start", int(col[2]), int(s.start_bit)),
                      ("length", int(col[3]), int(s.size)), ("signed", col[4] == "1", bool(s.is_signed)),
                      ("little endian", True, bool(s.is_little_endian)), ("unit", col[9], s.unit),
                      ("receivers", receivers, list(s.receivers))]
            for k, a, b in checks:
                if a != b:
                    errors.append(f"{frame.name}.{col[1]}: {k} C++ {a!r} DBC {b!r}")
            for k, a, b in [("factor", col[5], s.factor), ("offset", col[6], s.offset),
                            ("min", col[7], s.min), ("max", col[8], s.max)]:
                if not close(a, b):
                    errors.append(f"{frame.name}.{col[1]}: {k} C++ {a} DBC {b}")
    for mid, f in frames.items():
        if mid not in seen:
            errors.append(f"DBC message 0x{mid:x} {f.name} missing from the C++ table")
    for e in errors:
        print("MISMATCH", e)
    n = len(db.frames)
    if frames_checked == 0:
        errors.append("dump_dictionary printed no encoded frames")
    print(f"canmatrix read {n} frames, {sum(len(f.signals) for f in db.frames)} signals, "
          f"decoded {frames_checked} C++-encoded frames; {len(errors)} mismatches")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
