#!/usr/bin/env python3
"""tables_check.py XCHECK SRCDIR WORKDIR - the tables of tools/dbc/hk_dbc2c.py --table.

  - the tables checked in beside this script (which test_p_cantable loads in every build) are
    byte for byte what the tool writes now from their DBCs, and the header it writes in the same
    run (--out beside --table) is still byte for byte tests/p_cansig's checked-in header;
  - every field of every table, read back by a reader written here (not the C one), equals what
    cantools loads from the DBC: ids, widths, FD, lengths, directions, periods, timeouts, and per
    signal the name, the plant signal it maps to (after the renames), start, length, byte order,
    type, multiplexing, scale, offset, min, max, safe value (float equality: the text reads back
    to the same double), unit; messages that carry no plant signal are left out and named in a
    comment; the end line's totals hold;
  - names and units outside plain ASCII tokens (a cp1252 DBC with a degree sign, a unit with a
    space) are quoted and escaped so that they read back to cantools' strings;
  - a refusal (extended multiplexing; --all-inputs with an input missing) writes no table and no
    header.
XCHECK is cantable_xcheck (its `dbc servo --json` gives the servo's signals).
"""
import json
import os
import re
import subprocess
import sys

import cantools

XCHECK, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
CANSIG = os.path.join(SRC, "..", "p_cansig")
TOOL = os.path.join(SRC, "..", "..", "tools", "dbc", "hk_dbc2c.py")
os.makedirs(WORK, exist_ok=True)
fails = []


def fail(msg):
    fails.append(msg)
    if len(fails) <= 20:
        print("MISMATCH", msg)


def tool(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True)


# ---- a reader of the table, independent of ports/socketcan/hk_can_table.c ----

TOKEN = re.compile(r'(?:[^\s"=]+=)?(?:"(?:[^"\\]|\\.)*"|[^\s"]+)')


def unquote(tok):
    if not tok.startswith('"'):
        return None if tok == "-" else tok
    out, body, i = bytearray(), tok[1:-1], 0
    while i < len(body):
        c = body[i]
        if c == "\\":
            if body[i + 1] == "x":
                out.append(int(body[i + 2:i + 4], 16))
                i += 4
                continue
            out += body[i + 1].encode()
            i += 2
            continue
        out += c.encode()
        i += 1
    return out.decode("utf-8")


def value(tok):
    k, v = tok.split("=", 1)
    return k, v


def read_table(path):
    lines = open(path, encoding="ascii").read().split("\n")
    assert lines[0] == "hilkit-can-table 1", lines[0]
    t = dict(plant=None, frames=[], comments=[], end=None)
    for line in lines[1:]:
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            t["comments"].append(s)
            continue
        toks = TOKEN.findall(s)
        kind = toks[0]
        if kind == "plant":
            t["plant"] = unquote(toks[1])
        elif kind == "frame":
            f = dict(name=unquote(toks[1]), sigs=[])
            f.update(value(x) for x in toks[2:])
            t["frames"].append(f)
        elif kind == "sig":
            g = dict(name=unquote(toks[1]))
            for x in toks[2:]:
                k, v = x.split("=", 1)
                g[k] = unquote(v) if k in ("plant", "unit") else v
            t["frames"][-1]["sigs"].append(g)
        elif kind == "end":
            t["end"] = dict(value(x) for x in toks[1:])
        else:
            raise ValueError(line)
    return t


def fnum(text):
    return float(text)


# ---- the comparison with cantools ----

def check_table(label, table_path, dbc_path, plant=None, renames=None, node=None, timeout_ms=100):
    t = read_table(table_path)
    db = cantools.database.load_file(dbc_path, strict=True, sort_signals=None)
    renames = renames or {}
    ins = {x["name"] for x in plant["inputs"]} if plant else set()
    outs = {x["name"] for x in plant["outputs"]} if plant else set()
    if (t["plant"] or None) != (plant["plant"] if plant else None):
        fail(f"{label}: plant line {t['plant']!r}")
    by_name = {f["name"]: f for f in t["frames"]}
    nsig = checked = 0
    for msg in db.messages:
        f = by_name.get(msg.name)
        mapped = [renames.get(s.name, s.name) for s in msg.signals]
        carries = plant is None or any(p in ins or p in outs for p in mapped)
        if not carries:
            if f is not None:
                fail(f"{label}: {msg.name} carries no plant signal but is a frame")
            if not any(msg.name in c for c in t["comments"]):
                fail(f"{label}: {msg.name} left out without its comment")
            continue
        if f is None:
            fail(f"{label}: message {msg.name} missing")
            continue
        if plant is None:
            direction = "tx" if node and node in msg.senders else "rx"
        else:
            direction = "rx" if any(p in ins for p in mapped) and not (node and node in msg.senders) else "tx"
        attrs = msg.dbc.attributes if msg.dbc is not None else {}
        tmo = int(attrs["HkRxTimeout"].value) if "HkRxTimeout" in attrs else timeout_ms
        want = dict(id=msg.frame_id, ext=int(msg.is_extended_frame), fd=int(bool(msg.is_fd) or msg.length > 8),
                    len=msg.length, dir=direction, period_us=(msg.cycle_time or 0) * 1000,
                    timeout_us=tmo * 1000 if direction == "rx" else 0, nsig=len(msg.signals))
        got = dict(id=int(f["id"], 16), ext=int(f["ext"]), fd=int(f["fd"]), len=int(f["len"]), dir=f["dir"],
                   period_us=int(f["period_us"]), timeout_us=int(f["timeout_us"]), nsig=int(f["nsig"]))
        if want != got:
            fail(f"{label}: frame {msg.name}: table {got}, cantools {want}")
        if len(f["sigs"]) != len(msg.signals):
            fail(f"{label}: frame {msg.name}: {len(f['sigs'])} sig lines for {len(msg.signals)} signals")
            continue
        for s, g, pn in zip(msg.signals, f["sigs"], mapped):
            nsig += 1
            if s.is_float:
                typ = "float32" if s.length == 32 else "float64"
            else:
                typ = "signed" if s.is_signed else "unsigned"
            mux, mux_val = "plain", 0
            if s.is_multiplexer:
                mux = "muxer"
            elif s.multiplexer_ids:
                mux, mux_val = "muxed", s.multiplexer_ids[0]
            has_range = s.minimum is not None and s.maximum is not None
            if plant is None:
                want_plant = None
            else:
                want_plant = pn if (pn in ins if direction == "rx" else pn in outs) else None
            want = dict(name=s.name, plant=want_plant, start=s.start, len=s.length,
                        order="motorola" if s.byte_order == "big_endian" else "intel", type=typ, mux=mux,
                        mux_val=mux_val, scale=float(s.scale), offset=float(s.offset),
                        min=float(s.minimum) if has_range else 0.0, max=float(s.maximum) if has_range else 0.0,
                        safe=float(s.initial) if isinstance(s.initial, (int, float)) else 0.0, unit=s.unit or None)
            gv = dict(name=g["name"], plant=g["plant"], start=int(g["start"]), len=int(g["len"]), order=g["order"],
                      type=g["type"], mux=g["mux"], mux_val=int(g["mux_val"]), scale=fnum(g["scale"]),
                      offset=fnum(g["offset"]), min=fnum(g["min"]), max=fnum(g["max"]), safe=fnum(g["safe"]),
                      unit=g["unit"])
            for k in want:
                checked += 1
                if want[k] != gv[k]:
                    fail(f"{label}: {msg.name}.{s.name}.{k}: table {gv[k]!r}, cantools {want[k]!r}")
    end = t["end"]
    if end is None or int(end["frames"]) != len(t["frames"]) or int(end["signals"]) != nsig:
        fail(f"{label}: end line {end}, {len(t['frames'])} frames and {nsig} signals")
    print(f"{label}: {len(t['frames'])} frames, {nsig} signals, {checked} fields equal to cantools' "
          f"(of {len(db.messages)} messages in the DBC)")


def same_bytes(generated, checked_in):
    a, b = open(generated, "rb").read(), open(checked_in, "rb").read()
    if a != b:
        fail(f"{os.path.basename(checked_in)}: the tool writes something else now (regenerate: see "
             f"tests/p_cantable/CMakeLists.txt)")
    else:
        print(f"{os.path.basename(checked_in)}: identical to the tool's output ({len(a)} bytes)")


plant_path = os.path.join(WORK, "servo.json")
with open(plant_path, "w") as f:
    f.write(subprocess.run([XCHECK, "dbc", "servo", "--json"], capture_output=True, text=True, check=True).stdout)
servo = json.load(open(plant_path))


def renames_of(path):
    ren = {}
    for line in open(path):
        line = line.split("#", 1)[0].strip()
        if line:
            a, b = line.split("=", 1) if "=" in line else line.split()
            ren[a.strip()] = b.strip()
    return ren


CASES = [
    # label, dbc, tool arguments, checked-in header (p_cansig) or None, check_table keywords
    ("layouts", os.path.join(CANSIG, "layouts.dbc"), ["--name", "hk_layouts"], "layouts_gen.h", {}),
    ("servo_ctl", os.path.join(CANSIG, "servo_ctl.dbc"),
     ["--plant", plant_path, "--rename", "voltage_cmd=u_a", "--node", "SERVO", "--name", "hk_servo_ctl"],
     "servo_ctl_gen.h", dict(plant=servo, renames={"voltage_cmd": "u_a"}, node="SERVO")),
    ("servo_bench", os.path.join(SRC, "servo_bench.dbc"),
     ["--plant", plant_path, "--rename-file", os.path.join(SRC, "servo_bench.rename"), "--all-inputs"], None,
     dict(plant=servo, renames=renames_of(os.path.join(SRC, "servo_bench.rename")))),
    ("servo_fb", os.path.join(SRC, "servo_fb.dbc"), ["--plant", plant_path, "--strict"], None, dict(plant=servo)),
]
for label, dbc, args, header, kw in CASES:
    table = os.path.join(WORK, label + ".table")
    hdr = os.path.join(WORK, label + ".h")
    r = tool(dbc, *args, "--table", table, "--out", hdr)
    if r.returncode:
        sys.exit(r.stderr)
    same_bytes(table, os.path.join(SRC, label + ".table"))
    if header:
        same_bytes(hdr, os.path.join(CANSIG, header))
    check_table(label, os.path.join(SRC, label + ".table"), dbc, **kw)

# odd names and units: cp1252 degree sign, a space, a backslash-free quote-free DBC as cantools allows
odd = os.path.join(WORK, "odd.dbc")
with open(odd, "wb") as f:
    f.write(('VERSION ""\n\nNS_ :\n\tCM_\n\nBS_:\n\nBU_: A B\n\n'
             'BO_ 300 Temps: 8 A\n SG_ t_oil : 0|16@1- (0.01,-40) [-40|150] "\u00b0C" B\n'
             ' SG_ torque : 16|16@1- (0.1,0) [-300|300] "N m" B\n'
             ' SG_ ratio : 32|8@1+ (0.0039215686274509803,0) [0|1] "%/100" B\n').encode("cp1252"))
r = tool(odd, "--table", os.path.join(WORK, "odd.table"))
if r.returncode:
    sys.exit(r.stderr)
text = open(os.path.join(WORK, "odd.table")).read()
if 'unit="\\xc2\\xb0C"' not in text or 'unit="N m"' not in text:
    fail(f"odd.table: units not quoted and escaped as expected:\n{text}")
check_table("odd", os.path.join(WORK, "odd.table"), odd)
data = bytes.fromhex("e80364ff80000000")
r = subprocess.run([XCHECK, "decode"], input=f"D Temps {data.hex()}\n", capture_output=True, text=True,
                   env=dict(os.environ, HK_CAN_TABLE=os.path.join(WORK, "odd.table")))
ref = cantools.database.load_file(odd, strict=True).get_message_by_name("Temps").decode(data, decode_choices=False)
got = [float.fromhex(v) for v in r.stdout.split()[3:]] if r.stdout.startswith("V Temps 3") else None
want = [min(max(float(ref[k]), lo), hi) for k, lo, hi in (("t_oil", -40, 150), ("torque", -300, 300), ("ratio", 0, 1))]
if r.returncode or "1 frames, 3 signals loaded" not in r.stderr or got != want:
    fail(f"odd.table: the C loader: exit {r.returncode}: {r.stderr.strip()}: decoded {r.stdout.strip()}, "
         f"cantools {want}")
else:
    print(f"odd.table: loaded by hk_can_table, a frame decoded as cantools does {got} ({r.stderr.strip()})")

# refusals write nothing
REFUSE = [
    ("extended multiplexing", 'VERSION ""\n\nNS_ :\n\tSG_MUL_VAL_\n\nBS_:\n\nBU_: A B\n\n'
     'BO_ 100 EXTMUX: 8 A\n SG_ sel M : 0|8@1+ (1,0) [0|0] "" B\n SG_ a m1 : 8|8@1+ (1,0) [0|0] "" B\n\n'
     'SG_MUL_VAL_ 100 a sel 1-1, 3-4;\n', [], "EXTMUX"),
    ("--all-inputs", open(os.path.join(SRC, "servo_fb.dbc")).read(), ["--plant", plant_path, "--all-inputs"], "u_a"),
]
for what, body, args, word in REFUSE:
    dbc = os.path.join(WORK, "refuse.dbc")
    open(dbc, "w").write(body)
    table, hdr = os.path.join(WORK, "refuse.table"), os.path.join(WORK, "refuse.h")
    for p in (table, hdr):
        if os.path.exists(p):
            os.remove(p)
    r = tool(dbc, *args, "--table", table, "--out", hdr)
    if r.returncode != 1 or os.path.exists(table) or os.path.exists(hdr) or word not in r.stderr:
        fail(f"refusal of {what}: exit {r.returncode}, table {os.path.exists(table)}, header {os.path.exists(hdr)}: "
             f"{r.stderr.strip()}")
    else:
        print(f"refused {what}, nothing written: {r.stderr.strip()}")

print(f"{len(fails)} mismatches")
sys.exit(1 if fails else 0)
