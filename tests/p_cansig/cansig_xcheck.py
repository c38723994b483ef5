#!/usr/bin/env python3
"""cansig_xcheck.py XCHECK LAYOUTS.dbc WORKDIR [servo] - hilkit's signal packing against cantools.

  layouts: every message of LAYOUTS.dbc (Intel, Motorola, signed, unsigned, float32, float64,
    multiplexed, bit 0, bit 63, bits crossing bytes, 1- and 64-bit signals, 29-bit ids, FD 64 bytes)
    - hilkit -> cantools: XCHECK encode packs random values; cantools decodes every frame (raw
      codes) and must find the codes an independent model of the rules gives (clamp to
      [min, max], round((v - offset) / scale) ties away from zero with Python's Decimal, clamp to
      the bit range, NaN keeps the previous frame's bits, read with a third bit extractor); and
      cantools, encoding those codes, must produce hilkit's bytes exactly (unused bits 0);
    - cantools -> hilkit: cantools encodes random codes over each signal's whole bit range
      (floats: random bit patterns with NaN and Inf), XCHECK decode unpacks them and must give
      cantools' decoded value exactly (clamped to [min, max]; NaN refused), and refuse short frames.
  servo: `hilkit dbc servo` (classic and --fd --ext) loads in cantools strict mode with no Python
    warning and no log record; values round-trip through the servo's default mapping within one
    raw step, both ways. With HK_HILKIT set the DBC comes from that program (`hilkit dbc`), else
    from XCHECK, which runs the same code (tools/hilkit/dbc.c); "servo" runs these checks alone.
Prints the counts; exits 1 on the first mismatches (up to 10 shown).
"""
import io
import logging
import math
import os
import random
import struct
import subprocess
import sys
import warnings
from decimal import ROUND_HALF_UP, Decimal

import cantools

XCHECK, LAYOUTS, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
ONLY_SERVO = len(sys.argv) > 4 and sys.argv[4] == "servo"
HILKIT = os.environ.get("HK_HILKIT")
os.makedirs(WORK, exist_ok=True)
N = int(os.environ.get("HK_XCHECK_N", "3000"))
FLT_MAX = struct.unpack("<f", b"\xff\xff\x7f\x7f")[0]
DBL_MAX = sys.float_info.max
fails = []


def fail(msg):
    fails.append(msg)
    if len(fails) <= 10:
        print("MISMATCH", msg)


def load_quiet(path):
    """cantools strict load with every Python warning and log record captured."""
    records = []

    class H(logging.Handler):
        def emit(self, r):
            records.append(r)

    h = H(level=logging.DEBUG)
    root = logging.getLogger()
    root.addHandler(h)
    old = root.level
    root.setLevel(logging.DEBUG)
    try:
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            db = cantools.database.load_file(path, strict=True, sort_signals=None)
    finally:
        root.removeHandler(h)
        root.setLevel(old)
    return db, [str(x.message) for x in w], [r.getMessage() for r in records if r.levelno >= logging.INFO]


def run(args, inp=None):
    r = subprocess.run([XCHECK] + args, input=inp, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr)
        sys.exit(f"{XCHECK} {' '.join(args)}: exit {r.returncode}")
    return r.stdout


# ---- an independent model of the frame bits and the rules ----

def extract(sig, data):
    """raw bits of sig in data: Intel from the little-endian integer, Motorola from the big-endian"""
    mask = (1 << sig.length) - 1
    if sig.byte_order == "little_endian":
        return (int.from_bytes(data, "little") >> sig.start) & mask
    lin = (sig.start // 8) * 8 + 7 - sig.start % 8
    return (int.from_bytes(data, "big") >> (len(data) * 8 - lin - sig.length)) & mask


def bits_of(sig, raw):
    """the bit pattern of a raw value as cantools decodes it (int or float)"""
    if sig.is_float:
        fmt = "<f" if sig.length == 32 else "<d"
        ifmt = "<I" if sig.length == 32 else "<Q"
        return struct.unpack(ifmt, struct.pack(fmt, raw))[0]
    return int(raw) & ((1 << sig.length) - 1)


def has_range(sig):
    return sig.minimum is not None and sig.maximum is not None and sig.minimum < sig.maximum


def expect_bits(sig, v, prev):
    """hilkit's packing rules, written again: the bits for physical value v"""
    if math.isnan(v):
        return extract(sig, prev)
    if has_range(sig):
        v = min(max(v, float(sig.minimum)), float(sig.maximum))
    r = (v - sig.offset) / sig.scale
    if sig.is_float:
        lim = FLT_MAX if sig.length == 32 else DBL_MAX
        r = min(max(r, -lim), lim)
        return bits_of(sig, r)
    if math.isinf(r):
        rr = r
    else:
        rr = int(Decimal(r).to_integral_value(rounding=ROUND_HALF_UP))  # ties away from zero
    lo, hi = (-(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1) if sig.is_signed else (0, (1 << sig.length) - 1)
    rr = lo if rr < lo else hi if rr > hi else rr
    return rr & ((1 << sig.length) - 1)


def raw_from_bits(sig, b):
    if sig.is_float:
        fmt = ("<I", "<f") if sig.length == 32 else ("<Q", "<d")
        return struct.unpack(fmt[1], struct.pack(fmt[0], b))[0]
    if sig.is_signed and b >> (sig.length - 1):
        return b - (1 << sig.length)
    return b


def active(msg, sig, data):
    if sig.multiplexer_ids is None:
        return True
    mux = next(s for s in msg.signals if s.is_multiplexer)
    return extract(mux, data) in sig.multiplexer_ids


def hexval(s):
    return float.fromhex(s) if s not in ("inf", "-inf", "nan", "-nan") else float(s)


# ---- hilkit -> cantools ----

def check_encode(db):
    out = run(["encode", str(random.getrandbits(32)), str(N)])
    counts = dict(frames=0, codes=0, bytes_equal=0, nan_kept=0, unknown_mux=0)
    prev = {}
    for line in out.splitlines():
        f = line.split()
        if f[0] == "P":
            prev[f[1]] = bytes.fromhex(f[2]) if f[2] != "-" else b""
            continue
        name, data, vals = f[1], bytes.fromhex(f[2]) if f[2] != "-" else b"", f[3:]
        msg = db.get_message_by_name(name)
        counts["frames"] += 1
        want = {}
        for sig, v in zip(msg.signals, vals):
            on = active(msg, sig, data)
            if (v != "-") != on:
                fail(f"{name}.{sig.name}: hilkit says present={v != '-'}, the switch says {on}")
                continue
            if v == "-":
                continue
            b = expect_bits(sig, hexval(v), prev[name])
            if math.isnan(hexval(v)):
                counts["nan_kept"] += 1
            want[sig.name] = b
        try:
            got = msg.decode(data, decode_choices=False, scaling=False, allow_truncated=False)
        except cantools.database.DecodeError:
            # a switch value the DBC does not list: cantools refuses the frame; the plain
            # signals are checked with the extractor alone
            counts["unknown_mux"] += 1
            for sig in msg.signals:
                if sig.name in want and extract(sig, data) != want[sig.name]:
                    fail(f"{name}.{sig.name}: bits {extract(sig, data):#x}, expected {want[sig.name]:#x}")
            continue
        if set(got) != set(want):
            fail(f"{name}: cantools decodes {sorted(got)}, hilkit packed {sorted(want)}")
            continue
        for sname, b in want.items():
            sig = msg.get_signal_by_name(sname)
            counts["codes"] += 1
            if bits_of(sig, got[sname]) != b:
                fail(f"{name}.{sname}: cantools decodes {got[sname]!r} (bits {bits_of(sig, got[sname]):#x}), "
                     f"the rules give bits {b:#x} for {vals[msg.signals.index(sig)]}")
        enc = msg.encode({k: raw_from_bits(msg.get_signal_by_name(k), b) for k, b in want.items()},
                         scaling=False, padding=False, strict=False)
        if bytes(enc) != data:
            fail(f"{name}: cantools encodes {bytes(enc).hex()}, hilkit packed {data.hex()}")
        else:
            counts["bytes_equal"] += 1
    print(f"hilkit -> cantools: {counts['frames']} frames of {len(db.messages)} messages, {counts['codes']} "
          f"signal codes equal, {counts['bytes_equal']} frames byte-equal to cantools' encoding, "
          f"{counts['nan_kept']} NaN refusals kept the previous bits, {counts['unknown_mux']} frames with an "
          f"unlisted switch value (checked by the extractor)")


# ---- cantools -> hilkit ----

def rand_raw(sig):
    if sig.is_float:
        k = random.randrange(64)
        if k == 0:
            return float("nan")
        if k == 1:
            return float("inf") * random.choice((1, -1))
        while True:
            if sig.length == 32:
                x = struct.unpack("<f", struct.pack("<I", random.getrandbits(32)))[0]
            else:
                x = struct.unpack("<d", struct.pack("<Q", random.getrandbits(64)))[0]
            if math.isfinite(x):
                return x
    lo, hi = (-(1 << (sig.length - 1)), (1 << (sig.length - 1)) - 1) if sig.is_signed else (0, (1 << sig.length) - 1)
    k = random.randrange(8)
    if k == 0:
        return lo
    if k == 1:
        return hi
    return random.randint(lo, hi)


def check_decode(db):
    lines, expect = [], []
    for msg in db.messages:
        muxer = next((s for s in msg.signals if s.is_multiplexer), None)
        ids = sorted({i for s in msg.signals if s.multiplexer_ids for i in s.multiplexer_ids})
        for _ in range(N):
            raws = {}
            muxval = random.choice(ids) if muxer is not None else None
            for sig in msg.signals:
                if sig is muxer:
                    raws[sig.name] = muxval
                elif sig.multiplexer_ids is None or muxval in sig.multiplexer_ids:
                    raws[sig.name] = rand_raw(sig)
            data = bytes(msg.encode(raws, scaling=False, padding=False, strict=False))
            ref = msg.decode(data, decode_choices=False, scaling=True)
            lines.append(f"D {msg.name} {data.hex() or '-'}")
            expect.append((msg, ref, raws))
        # a frame one byte short is refused
        if msg.length > 0:
            lines.append(f"D {msg.name} {(b'x' * (msg.length - 1)).hex() or '-'}")
            expect.append((msg, None, None))
    out = run(["decode"], "\n".join(lines) + "\n").splitlines()
    counts = dict(frames=0, values=0, clamped=0, nan=0, short=0, inexact_big=0)
    for line, (msg, ref, raws) in zip(out, expect):
        f = line.split()
        if ref is None:
            counts["short"] += 1
            if f[2] != "-1":
                fail(f"{msg.name}: a short frame gave {f[2]}, not -1")
            continue
        counts["frames"] += 1
        for sig, v in zip(msg.signals, f[3:]):
            if sig.name not in ref:
                if v != "-":
                    fail(f"{msg.name}.{sig.name}: hilkit decoded {v}, cantools has no such signal in the frame")
                continue
            want = float(ref[sig.name])
            if math.isnan(want):
                counts["nan"] += 1
                if v != "-":
                    fail(f"{msg.name}.{sig.name}: NaN decoded as {v}, not refused")
                continue
            if has_range(sig) and (want < sig.minimum or want > sig.maximum):
                want = min(max(want, float(sig.minimum)), float(sig.maximum))
                counts["clamped"] += 1
            if v == "-":
                fail(f"{msg.name}.{sig.name}: hilkit refused {ref[sig.name]!r}")
                continue
            got = hexval(v)
            counts["values"] += 1
            big = not sig.is_float and abs(raws[sig.name]) >= 1 << 53
            if got != want and not (big and abs(got - want) <= 2.3e-16 * abs(want)):
                fail(f"{msg.name}.{sig.name}: raw {raws[sig.name]!r}: hilkit {got!r}, cantools {want!r}")
            elif got != want:
                counts["inexact_big"] += 1
    print(f"cantools -> hilkit: {counts['frames']} frames, {counts['values']} values equal "
          f"({counts['clamped']} clamped to [min, max], {counts['inexact_big']} codes beyond 2^53 within one "
          f"rounding of the exact product), {counts['nan']} NaN refused, {counts['short']} short frames refused")


# ---- hilkit dbc servo ----

def check_servo():
    for extra in ([], ["--fd", "--ext", "--base-id", "0x18DA0000"]):
        path = os.path.join(WORK, "servo%s.dbc" % ("_fd" if extra else ""))
        if HILKIT:
            r = subprocess.run([HILKIT, "dbc", "servo", "--out", path] + extra, capture_output=True, text=True)
            if r.returncode:
                sys.exit(f"{HILKIT} dbc servo: exit {r.returncode}: {r.stderr}")
        else:
            run(["dbc", "servo", "--out", path] + extra)
        db, warns, logs = load_quiet(path)
        if warns or logs:
            fail(f"hilkit dbc servo {' '.join(extra)}: cantools warned {warns} / logged {logs}")
        print(f"{'hilkit' if HILKIT else 'cansig_xcheck'} dbc servo {' '.join(extra)}: {len(db.messages)} messages, {len(warns)} warnings, "
              f"{len(logs)} log records (strict load)")
        if extra:
            if not all(m.is_fd and m.is_extended_frame for m in db.messages):
                fail("hilkit dbc servo --fd --ext: not every message is CAN FD with a 29-bit id")
            continue
        # hilkit packs -> cantools decodes
        worst_tx = 0.0
        out = run(["servo-tx", str(random.getrandbits(32)), str(N)])
        n_tx = 0
        for line in out.splitlines():
            f = line.split()
            msg = db.get_message_by_name(f[1])
            dec = msg.decode(bytes.fromhex(f[2]), decode_choices=False)
            for sig, v in zip(msg.signals, f[3:]):
                err = abs(dec[sig.name] - hexval(v)) / sig.scale
                worst_tx = max(worst_tx, err)
                n_tx += 1
                if err > 0.5 + 1e-6:
                    fail(f"servo {msg.name}.{sig.name}: sent {hexval(v)!r}, cantools decodes {dec[sig.name]!r}")
        # cantools encodes -> hilkit unpacks
        lines, sent = [], []
        for msg in db.messages:
            for _ in range(N):
                vals = {s.name: random.uniform(s.minimum, s.maximum) for s in msg.signals}
                data = msg.encode(vals, strict=True)
                lines.append(f"D {msg.name} {bytes(data).hex()}")
                sent.append((msg, vals))
        out = run(["servo-rx"], "\n".join(lines) + "\n").splitlines()
        worst_rx, n_rx = 0.0, 0
        for line, (msg, vals) in zip(out, sent):
            f = line.split()
            for sig, v in zip(msg.signals, f[3:]):
                err = abs(hexval(v) - vals[sig.name]) / sig.scale
                worst_rx = max(worst_rx, err)
                n_rx += 1
                if err > 1.0:
                    fail(f"servo {msg.name}.{sig.name}: cantools sent {vals[sig.name]!r}, hilkit decoded {v}")
        print(f"servo round trips: {n_tx} values hilkit -> cantools, worst {worst_tx:.3f} raw steps; "
              f"{n_rx} values cantools -> hilkit, worst {worst_rx:.3f} raw steps (limit 1)")


def main():
    seed = int(os.environ.get("HK_XCHECK_SEED", "20261215"))  # fixed: a failure repeats
    random.seed(seed)
    print(f"cantools {cantools.__version__}, seed {seed} (HK_XCHECK_SEED sets another), N = {N} per message")
    db, warns, logs = load_quiet(LAYOUTS)
    for m in db.messages:
        m.unused_bit_pattern = 0  # hilkit sends unused bits as 0 (cantools' DBC default is 1s)
    if not ONLY_SERVO:
        check_encode(db)
        check_decode(db)
    check_servo()
    if fails:
        print(f"{len(fails)} mismatches")
        return 1
    print("all equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
