#!/usr/bin/env python3
"""hk_dbc2c.py - the DBC importer: a DBC file (any file cantools loads) to a C header with the
static message and signal tables of ports/socketcan/hk_can_sig.h and the frame table of
hk_can_map.h, its signals mapped to a plant's external inputs and outputs by name.

    hk_dbc2c.py FILE.dbc [--plant SIGNALS.json] [--out HEADER] [--table TABLE] [--name PREFIX]
                [--rename DBC_SIGNAL=PLANT_SIGNAL ...] [--rename-file FILE] [--strict]
                [--all-inputs] [--node NODE] [--timeout-ms T]

--out writes the C header (standard output when neither --out nor --table is given); --table
writes the same mapping as a text table that `hilkit run PLANT --can IFACE --can-table TABLE`
loads at run time (ports/socketcan/hk_can_table.h reads it; its grammar is below).

SIGNALS.json is what `hilkit dbc PLANT --json` prints: {"plant": ..., "inputs": [{"name",
"unit", "min", "max"}...], "outputs": [...]}. A DBC signal maps to the plant signal of the same
name (after --rename / --rename-file, one `DBC_SIGNAL PLANT_SIGNAL` or `DBC=PLANT` per line, #
comments). A message whose mapped signals are plant inputs is an RX frame (the plant receives
it), one whose mapped signals are plant outputs a TX frame; --node NODE settles a message whose
names fit both (sender NODE: TX). Messages with no mapped signal get message tables but no frame
(without --plant every message is a frame, RX unless its sender is --node, nothing mapped).
Periods come from GenMsgCycleTime, RX timeouts from HkRxTimeout (ms) or --timeout-ms (default
100), safe values from GenSigStartValue (scaled), else 0.

Refused, with the message and signal named (exit status 1, nothing written):
  - extended multiplexing (SG_MUL_VAL_, several switch values, a multiplexed switch, two switches);
  - a multiplexer switch that is not an unsigned integer of at most 32 bits with scale 1, offset 0;
  - signals longer than 64 bits, float signals not of 32/64 bits, scale <= 0, non-finite numbers;
  - messages longer than 64 bytes (or longer than 8 without CAN FD), with more than 64 signals,
    container messages, extended ids beyond 29 bits;
  - a message mixing plant inputs and outputs, or whose direction is ambiguous without --node;
  - a plant input fed by two DBC signals; a --rename naming no DBC signal or no plant signal;
  - with --strict, a DBC signal whose name matches no plant signal;
  - with --all-inputs, a plant input that no DBC signal feeds.
cantools loads the file in strict mode (overlapping signals and the like are its refusals).

The table (version 1; ports/socketcan/hk_can_table.h has the grammar and every limit):
    hilkit-can-table 1
    # comments and blank lines anywhere after the first line
    plant servo                      (the plant --plant named; omitted without --plant)
    frame CMD id=0x200 ext=0 fd=0 len=8 dir=rx period_us=10000 timeout_us=50000 nsig=2
    sig voltage_cmd plant=u_a start=7 len=16 order=motorola type=signed mux=plain mux_val=0 ...
        ... scale=0.001 offset=0.0 min=-12.0 max=12.0 safe=1.5 unit="V"     (on one line)
    ...
    end frames=3 signals=8
Every key is written, once; numbers are Python's repr of the double (shortest text that reads
back to the same bits with a correctly rounded strtod); `-` is "none" (plant, unit); names that
are not plain tokens and every unit are quoted ("..." with \\\\, \\" and \\xHH escapes).
Messages that carry no plant signal are in the header's message tables but not in the mapping:
the table lists them as comments.
"""
import argparse
import json
import math
import re
import sys

try:
    import cantools
except ImportError:  # pragma: no cover
    sys.exit("hk_dbc2c.py: cantools is missing: run it with the venv of tools/pyenv.sh")


class Refusal(Exception):
    pass


def c_str(s):
    if s is None:
        return "NULL"
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) > 0x7E:
            out.extend("\\%03o" % b for b in ch.encode("utf-8"))
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def c_num(x):
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(x)
    r = repr(x)
    return r if ("e" in r or "." in r) else r + ".0"


def c_ident(s):
    s = re.sub(r"[^A-Za-z0-9_]", "_", s)
    return s if re.match(r"[A-Za-z_]", s) else "_" + s


def load_renames(args):
    ren = {}
    for item in args.rename or []:
        if "=" not in item:
            raise Refusal(f"--rename {item}: expected DBC_SIGNAL=PLANT_SIGNAL")
        a, b = item.split("=", 1)
        ren[a.strip()] = b.strip()
    if args.rename_file:
        with open(args.rename_file) as f:
            for n, line in enumerate(f, 1):
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                parts = line.split("=", 1) if "=" in line else line.split()
                if len(parts) != 2:
                    raise Refusal(f"{args.rename_file}:{n}: expected 'DBC_SIGNAL PLANT_SIGNAL'")
                ren[parts[0].strip()] = parts[1].strip()
    return ren


def mul_val_lines(text):
    """(frame id, signal) of every SG_MUL_VAL_ line: extended multiplexing."""
    out = []
    for m in re.finditer(r"^\s*SG_MUL_VAL_\s+(\d+)\s+(\w+)\s+(\w+)", text, re.M):
        out.append((int(m.group(1)) & 0x7FFFFFFF, m.group(2), m.group(3)))
    return out


def sig_entry(msg, s, muxer_name):
    where = f"message {msg.name} signal {s.name}"
    if s.length < 1 or s.length > 64:
        raise Refusal(f"{where}: {s.length} bits (hilkit carries 1..64)")
    if s.is_float and s.length not in (32, 64):
        raise Refusal(f"{where}: a float signal of {s.length} bits (32 or 64)")
    scale, offset = float(s.scale), float(s.offset)
    if not (math.isfinite(scale) and scale > 0 and math.isfinite(offset)):
        raise Refusal(f"{where}: scale {s.scale} offset {s.offset} (scale must be > 0, both finite)")
    lo = 0.0 if s.minimum is None else float(s.minimum)
    hi = 0.0 if s.maximum is None else float(s.maximum)
    if s.minimum is None or s.maximum is None:
        lo = hi = 0.0
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise Refusal(f"{where}: range [{s.minimum}, {s.maximum}] (finite, min <= max)")
    order = "HK_CAN_MOTOROLA" if s.byte_order == "big_endian" else "HK_CAN_INTEL"
    if s.is_float:
        typ = "HK_CAN_FLOAT32" if s.length == 32 else "HK_CAN_FLOAT64"
    else:
        typ = "HK_CAN_SIGNED" if s.is_signed else "HK_CAN_UNSIGNED"
    mux, mux_val = "HK_CAN_PLAIN", 0
    if s.is_multiplexer:
        if s.is_signed or s.is_float or s.length > 32 or scale != 1.0 or offset != 0.0:
            raise Refusal(f"{where}: a multiplexer switch must be unsigned, at most 32 bits, scale 1, offset 0")
        mux = "HK_CAN_MUXER"
    if s.multiplexer_ids is not None:
        if s.is_multiplexer:
            raise Refusal(f"{where}: a multiplexed multiplexer switch (extended multiplexing)")
        if len(s.multiplexer_ids) != 1:
            raise Refusal(f"{where}: multiplexed by several switch values {s.multiplexer_ids} (extended multiplexing)")
        if s.multiplexer_signal != muxer_name:
            raise Refusal(f"{where}: multiplexed by {s.multiplexer_signal}, not the message's switch (extended multiplexing)")
        mux, mux_val = "HK_CAN_MUXED", int(s.multiplexer_ids[0])
        if mux_val < 0 or mux_val > 0xFFFFFFFF:
            raise Refusal(f"{where}: multiplexer value {mux_val} beyond 32 bits")
    return (s.name, s.unit or None, s.start, s.length, order, typ, mux, mux_val, scale, offset, lo, hi)


def convert(args, text, db, plant):
    ren = load_renames(args)
    ins = {x["name"]: x for x in plant["inputs"]} if plant else {}
    outs = {x["name"]: x for x in plant["outputs"]} if plant else {}
    all_dbc_sigs = {s.name for m in db.messages for s in m.signals}
    for a, b in ren.items():
        if a not in all_dbc_sigs:
            raise Refusal(f"--rename {a}={b}: no DBC signal called {a}")
        if plant and b not in ins and b not in outs:
            raise Refusal(f"--rename {a}={b}: plant {plant['plant']} has no input or output called {b}")
    mulval = mul_val_lines(text)
    msgs, frames, fed = [], [], {}
    ids = {}
    for msg in db.messages:
        if getattr(msg, "is_container", False):
            raise Refusal(f"message {msg.name}: a container message (not carried)")
        for fid, sname, _ in mulval:
            if fid == msg.frame_id:
                raise Refusal(f"message {msg.name} signal {sname}: SG_MUL_VAL_ (extended multiplexing)")
        fd = bool(msg.is_fd) or msg.length > 8
        if msg.length > 64:
            raise Refusal(f"message {msg.name}: {msg.length} bytes (at most 64)")
        if len(msg.signals) > 64:
            raise Refusal(f"message {msg.name}: {len(msg.signals)} signals (at most 64)")
        if msg.frame_id > (0x1FFFFFFF if msg.is_extended_frame else 0x7FF):
            raise Refusal(f"message {msg.name}: id {msg.frame_id:#x} too wide")
        key = (msg.frame_id, msg.is_extended_frame)
        if key in ids:
            raise Refusal(f"messages {ids[key]} and {msg.name}: both have id {msg.frame_id:#x}")
        ids[key] = msg.name
        switches = [s.name for s in msg.signals if s.is_multiplexer]
        if len(switches) > 1:
            raise Refusal(f"message {msg.name} signal {switches[1]}: a second multiplexer switch (extended multiplexing)")
        muxer = switches[0] if switches else None
        sigs = [sig_entry(msg, s, muxer) for s in msg.signals]
        if any(s.multiplexer_ids is not None for s in msg.signals) and muxer is None:
            bad = next(s for s in msg.signals if s.multiplexer_ids is not None)
            raise Refusal(f"message {msg.name} signal {bad.name}: multiplexed but the message has no switch (extended multiplexing)")
        # mapping by name
        pnames, dirs = [], []
        for s in msg.signals:
            pn = ren.get(s.name, s.name)
            cand = set()
            if pn in ins:
                cand.add("RX")
            if pn in outs:
                cand.add("TX")
            if not cand:
                if args.strict and plant:
                    raise Refusal(f"message {msg.name} signal {s.name}: matches no input or output of plant "
                                  f"{plant['plant']} (--strict)")
                pnames.append(None)
            else:
                pnames.append(pn)
            dirs.append(cand)
        mapped = [d for d in dirs if d]
        sender_is_node = bool(args.node) and args.node in (msg.senders or [])
        if mapped:
            both = set.intersection(*mapped)
            if not both:
                i_in = next(i for i, d in enumerate(dirs) if d == {"RX"})
                i_out = next(i for i, d in enumerate(dirs) if d == {"TX"})
                raise Refusal(f"message {msg.name}: signal {msg.signals[i_in].name} is a plant input and signal "
                              f"{msg.signals[i_out].name} a plant output (a frame goes one way)")
            if len(both) == 2:
                if not args.node:
                    raise Refusal(f"message {msg.name} signal {msg.signals[dirs.index(mapped[0])].name}: names fit both plant "
                                  f"inputs and outputs; say --node PLANT_NODE")
                direction = "TX" if sender_is_node else "RX"
            else:
                direction = both.pop()
            # a name of the other direction is not this frame's plant signal
            pnames = [pn if (pn and direction in d) else None for pn, d in zip(pnames, dirs)]
        elif plant:
            direction = None
        else:
            direction = "TX" if sender_is_node else "RX"
        if direction == "RX":
            for s, pn in zip(msg.signals, pnames):
                if pn is None:
                    continue
                if pn in fed:
                    raise Refusal(f"message {msg.name} signal {s.name}: plant input {pn} is already fed by "
                                  f"message {fed[pn][0]} signal {fed[pn][1]}")
                fed[pn] = (msg.name, s.name)
        safe = [float(s.initial) if isinstance(s.initial, (int, float)) else 0.0 for s in msg.signals]
        period_ms = msg.cycle_time or 0
        attrs = msg.dbc.attributes if msg.dbc is not None else {}
        timeout_ms = int(attrs["HkRxTimeout"].value) if "HkRxTimeout" in attrs else args.timeout_ms
        msgs.append(dict(msg=msg, cname=c_ident(msg.name), fd=fd, sigs=sigs))
        if direction:
            frames.append(dict(m=msgs[-1], cname=c_ident(msg.name), dir=direction, period_us=int(period_ms) * 1000,
                               timeout_us=timeout_ms * 1000 if direction == "RX" else 0, plant=pnames, safe=safe))
    if args.all_inputs and plant:
        for name in ins:
            if name not in fed:
                raise Refusal(f"plant input {name}: no DBC signal feeds it (--all-inputs)")
    return msgs, frames


def write_header(args, msgs, frames, plant, out):
    p = args.name
    P = p.upper()
    w = out.write
    w(f"/* {p} - CAN tables generated by tools/dbc/hk_dbc2c.py from {args.dbc.split('/')[-1]}"
      f" (cantools {cantools.__version__}){' for plant ' + plant['plant'] if plant else ''}.\n"
      f" * Do not edit: regenerate. Layouts for ports/socketcan/hk_can_sig.h, frames for hk_can_map.h\n"
      f" * (hk_can_map_bind(map, sys, plant, {p}_frames, {P}_NFRAME, msg)). */\n")
    w(f"#ifndef {P}_H\n#define {P}_H\n\n#include <stddef.h>\n\n#include \"hk_can_map.h\"\n\n")
    for m in msgs:
        msg, cn = m["msg"], m["cname"]
        w(f"/* {msg.name}: id {msg.frame_id:#x}{' (29-bit)' if msg.is_extended_frame else ''}, {msg.length} bytes"
          f"{', CAN FD' if m['fd'] else ''}, sent by {', '.join(msg.senders) or '-'} */\n")
        w(f"static const hk_can_sig {p}_{cn}_sig[] = {{\n")
        for (name, unit, start, length, order, typ, mux, mux_val, scale, offset, lo, hi) in m["sigs"]:
            w(f"  {{{c_str(name)}, {c_str(unit)}, {start}, {length}, {order}, {typ}, {mux}, {mux_val}u, "
              f"{c_num(scale)}, {c_num(offset)}, {c_num(lo)}, {c_num(hi)}}},\n")
        if not m["sigs"]:
            w("  {NULL, NULL, 0, 0, 0, 0, 0, 0u, 0.0, 0.0, 0.0, 0.0},\n")
        w("};\n")
        w(f"static const hk_can_msg {p}_{cn} = {{{c_str(msg.name)}, {msg.frame_id:#x}u, "
          f"{int(msg.is_extended_frame)}, {int(m['fd'])}, {msg.length}, {len(m['sigs'])}, {p}_{cn}_sig}};\n\n")
    w(f"/* every message of the file */\n#define {P}_NMSG {len(msgs)}\n")
    w(f"static const hk_can_msg *const {p}_msgs[] = {{\n")
    for m in msgs:
        w(f"  &{p}_{m['cname']},\n")
    if not msgs:
        w("  NULL,\n")
    w("};\n\n")
    for fr in frames:
        cn = fr["cname"]
        w(f"static const char *const {p}_{cn}_plant[] = {{{', '.join(c_str(x) for x in fr['plant']) or 'NULL'}}};\n")
        w(f"static const double {p}_{cn}_safe[] = {{{', '.join(c_num(x) for x in fr['safe']) or '0.0'}}};\n")
    w(f"\n/* the frames of the mapping: direction seen from the plant */\n#define {P}_NFRAME {len(frames)}\n")
    w(f"static const hk_can_frame_def {p}_frames[] = {{\n")
    for fr in frames:
        cn = fr["cname"]
        w(f"  {{&{p}_{cn}, HK_CAN_{fr['dir']}, {fr['period_us']}u, {fr['timeout_us']}u, {p}_{cn}_plant, {p}_{cn}_safe}},\n")
    if not frames:
        w("  {NULL, 0, 0u, 0u, NULL, NULL},\n")
    w("};\n\n#endif\n")


def t_str(s, quote=False):
    """a table token: bare when it can be, else quoted (backslash escapes for backslash, quote and bytes)"""
    if s is None:
        return "-"
    if not quote and s and s != "-" and re.fullmatch(r'[!#-<>-\[\]-~]+', s):
        return s
    out = []
    for b in s.encode("utf-8"):
        ch = chr(b)
        if ch in '"\\':
            out.append("\\" + ch)
        elif b < 0x20 or b > 0x7E:
            out.append("\\x%02x" % b)
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def t_num(x):
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(x)
    return repr(x)


T_ORDER = {"HK_CAN_INTEL": "intel", "HK_CAN_MOTOROLA": "motorola"}
T_TYPE = {"HK_CAN_UNSIGNED": "unsigned", "HK_CAN_SIGNED": "signed", "HK_CAN_FLOAT32": "float32",
          "HK_CAN_FLOAT64": "float64"}
T_MUX = {"HK_CAN_PLAIN": "plain", "HK_CAN_MUXER": "muxer", "HK_CAN_MUXED": "muxed"}


def write_table(args, msgs, frames, plant, out):
    w = out.write
    w("hilkit-can-table 1\n")
    w(f"# written by tools/dbc/hk_dbc2c.py from {args.dbc.split('/')[-1]} (cantools {cantools.__version__})"
      f"{' for plant ' + plant['plant'] if plant else ''}; do not edit: regenerate\n")
    w("# hilkit run PLANT --can IFACE --can-table FILE loads it (ports/socketcan/hk_can_table.h)\n")
    if plant:
        w(f"plant {t_str(plant['plant'])}\n")
    in_map = {id(fr["m"]) for fr in frames}
    for m in msgs:
        if id(m) not in in_map:
            w(f"# message {t_str(m['msg'].name)} (id {m['msg'].frame_id:#x}) carries no plant signal: not in the mapping\n")
    nsig = 0
    for fr in frames:
        m = fr["m"]
        msg = m["msg"]
        w(f"\nframe {t_str(msg.name)} id={msg.frame_id:#x} ext={int(msg.is_extended_frame)} fd={int(m['fd'])} "
          f"len={msg.length} dir={fr['dir'].lower()} period_us={fr['period_us']} timeout_us={fr['timeout_us']} "
          f"nsig={len(m['sigs'])}\n")
        for sg, pn, safe in zip(m["sigs"], fr["plant"], fr["safe"]):
            (name, unit, start, length, order, typ, mux, mux_val, scale, offset, lo, hi) = sg
            w(f"sig {t_str(name)} plant={t_str(pn)} start={start} len={length} order={T_ORDER[order]} "
              f"type={T_TYPE[typ]} mux={T_MUX[mux]} mux_val={mux_val} scale={t_num(scale)} offset={t_num(offset)} "
              f"min={t_num(lo)} max={t_num(hi)} safe={t_num(safe)} unit={t_str(unit, quote=unit is not None)}\n")
            nsig += 1
    w(f"\nend frames={len(frames)} signals={nsig}\n")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="hk_dbc2c.py", description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dbc")
    ap.add_argument("--plant", help="the plant's signals: hilkit dbc PLANT --json > FILE")
    ap.add_argument("--out", help="the header (default: standard output, unless --table is given)")
    ap.add_argument("--table", help="the run-time table (hilkit run --can-table; ports/socketcan/hk_can_table.h)")
    ap.add_argument("--name", help="prefix of the C names (default hk_dbc_<file stem>)")
    ap.add_argument("--rename", action="append", metavar="DBC=PLANT")
    ap.add_argument("--rename-file")
    ap.add_argument("--strict", action="store_true", help="every DBC signal must name a plant signal")
    ap.add_argument("--all-inputs", action="store_true", help="every plant input must be fed")
    ap.add_argument("--node", help="the DBC node that is the plant (settles ambiguous directions)")
    ap.add_argument("--timeout-ms", type=int, default=100, help="RX timeout without HkRxTimeout (default 100)")
    args = ap.parse_args(argv)
    if not args.name:
        stem = re.sub(r"\.[^.]*$", "", args.dbc.split("/")[-1])
        args.name = "hk_dbc_" + c_ident(stem).lower()
    args.name = c_ident(args.name)
    try:
        with open(args.dbc, encoding="cp1252", errors="replace") as f:
            text = f.read()
        try:
            db = cantools.database.load_string(text, database_format="dbc", strict=True, sort_signals=None)
        except Exception as e:
            raise Refusal(f"cantools cannot load it: {e}")
        plant = None
        if args.plant:
            with open(args.plant) as f:
                plant = json.load(f)
        msgs, frames = convert(args, text, db, plant)
    except Refusal as e:
        print(f"hk_dbc2c.py: {args.dbc}: {e}", file=sys.stderr)
        return 1
    import io
    texts = []
    if args.table:
        buf = io.StringIO()
        write_table(args, msgs, frames, plant, buf)
        texts.append((args.table, buf.getvalue()))
    if args.out:
        buf = io.StringIO()
        write_header(args, msgs, frames, plant, buf)
        texts.append((args.out, buf.getvalue()))
    elif not args.table:
        write_header(args, msgs, frames, plant, sys.stdout)
    for path, text in texts:
        with open(path, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
