#!/usr/bin/env python3
"""cd_cantools.py - cantools (PyPI 45.1.0) as the independent reader of hilkit's candump logs.

  cd_cantools.py values DBC LOG EXPECT  `cantools decode --single-line DBC < LOG` must decode
      line i of LOG as the message and signal values of line i of EXPECT
      ("Name sig=value sig=value", values as %.17g): every value identical (==, not close)
  cd_cantools.py frames LOG EXPECT      cantools' log reader (the parser `cantools decode`
      uses) must find in line i of LOG the id and bytes of line i of EXPECT ("ID HEX" in hex,
      "-" for an error frame, which cantools skips by design, "R ID" for a remote request)
Prints a summary; exits 1 on the first difference.
"""
import subprocess
import sys


def fail(msg):
    print("cd_cantools.py: " + msg, file=sys.stderr)
    sys.exit(1)


def values(dbc, log, expect):
    with open(log, "rb") as f:
        out = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", dbc],
                             stdin=f, capture_output=True, text=True, check=True).stdout
    got = out.splitlines()
    exp = open(expect).read().splitlines()
    if len(got) != len(exp):
        fail("%d decoded lines, %d expected" % (len(got), len(exp)))
    nvals = 0
    for i, (g, e) in enumerate(zip(got, exp)):
        if " :: " not in g:
            fail("line %d not decoded: %r" % (i, g))
        dec = g.split(" :: ", 1)[1]
        name, _, rest = dec.partition("(")
        if not rest.endswith(")"):
            fail("line %d: %r" % (i, dec))
        sigs = {}
        for part in rest[:-1].split(", "):
            k, _, v = part.partition(": ")
            sigs[k] = float(v.split(" ")[0])
        ename, *evals = e.split()
        if name != ename:
            fail("line %d: message %s, expected %s (%r)" % (i, name, ename, g))
        for ev in evals:
            k, _, v = ev.partition("=")
            if k not in sigs or sigs[k] != float(v):
                fail("line %d: %s = %r, expected %s (%r)" % (i, k, sigs.get(k), v, g))
            nvals += 1
        if len(sigs) != len(evals):
            fail("line %d: signals %s, expected %s" % (i, sorted(sigs), e))
    print("cantools decode: %d frames, %d signal values identical" % (len(got), nvals))


def frames(log, expect):
    from cantools import logreader
    exp = open(expect).read().splitlines()
    n = 0
    with open(log) as f:
        parsed = list(logreader.Parser(f).iterlines(keep_unknowns=True))
    if len(parsed) != len(exp):
        fail("%d lines read, %d expected" % (len(parsed), len(exp)))
    counts = {"data": 0, "remote": 0, "error": 0}
    for i, ((line, frame), e) in enumerate(zip(parsed, exp)):
        if e == "-":
            if frame is not None:
                fail("line %d: error frame read as a frame: %r" % (i, line))
            counts["error"] += 1
            continue
        if frame is None:
            fail("line %d not read: %r" % (i, line))
        if e.startswith("R "):
            if frame.frame_id != int(e[2:], 16):
                fail("line %d: id %x, expected %s" % (i, frame.frame_id, e))
            counts["remote"] += 1
            continue
        fid, _, data = e.partition(" ")
        if frame.frame_id != int(fid, 16) or frame.data != bytes.fromhex(data):
            fail("line %d: %x %s, expected %s (%r)" % (i, frame.frame_id, frame.data.hex(), e, line))
        counts["data"] += 1
        n += 1
    print("cantools log reader: %d lines, %d data frames identical, %d remote requests, "
          "%d error frames skipped" % (len(parsed), counts["data"], counts["remote"],
                                        counts["error"]))


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "values":
        values(*sys.argv[2:])
    elif len(sys.argv) == 4 and sys.argv[1] == "frames":
        frames(*sys.argv[2:])
    else:
        fail("usage: values DBC LOG EXPECT | frames LOG EXPECT")
