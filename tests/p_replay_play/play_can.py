"""play_can.py - `hilkit replay play` of a candump log onto SocketCAN (label can: in the QEMU guest of
tests/support/hk_canvm.sh, vcan0 and vcan1 with mtu 72).

A candump log (the text format of can-utils' candump -L, written here) on two logged interfaces,
can0 and can1: standard and extended identifiers, remote requests, CAN FD with and without BRS,
5 ms apart. The receiver is Python's own raw CAN socket (socket.AF_CAN, CAN_RAW_FD_FRAMES), one
per vcan, not the tool's code. Checked: with --can-map can0=vcan0 --can-map can1=vcan1 every frame
arrives on its mapped interface, identifier, flags and bytes equal, in the log's order; with
--can vcan0 all of them arrive there in the log's order. The timing against the log's / speed is
printed. Run on a host without vcan: skipped (77); in the guest (HK_CANVM=1) that is a failure.
Environment: HK_HILKIT, HK_WORK.
"""
import os
import select
import socket
import struct
import subprocess
import sys
import threading
import time

HILKIT = os.environ["HK_HILKIT"]
WORK = os.path.join(os.environ["HK_WORK"], "can")
os.makedirs(WORK, exist_ok=True)
EFF, RTR = 0x80000000, 0x40000000
fails = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        fails.append(what)


def open_can(ifname):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FD_FRAMES, 1)
    s.bind((ifname,))
    return s


try:
    rx = {i: open_can(i) for i in ("vcan0", "vcan1")}
except OSError as e:
    print(f"no vcan0/vcan1 here ({e})", flush=True)
    sys.exit(1 if os.environ.get("HK_CANVM") == "1" else 77)


def frames():
    """(utime, logged interface, can_id with flags, data, fd, brs) and the log's text."""
    t0 = 1_700_000_000_000_000
    out, lines = [], []
    for i in range(120):
        ut = t0 + i * 5000
        iface = "can1" if i % 3 == 2 else "can0"
        k = i % 6
        if k == 0:
            cid, data, fd, brs = 0x100 + i, bytes([i, i ^ 0x55, 0xAA]), 0, 0
            txt = f"{cid:03X}#{data.hex().upper()}"
        elif k == 1:
            cid, data, fd, brs = (0x1234500 + i) | EFF, bytes(range(i % 9)), 0, 0
            txt = f"{cid & 0x1FFFFFFF:08X}#{data.hex().upper()}"
        elif k == 2:
            cid, data, fd, brs = 0x200 | RTR, b"", 0, 0
            txt = "200#R"
        elif k == 3:
            cid, data, fd, brs = 0x300 + i, bytes((i + j) & 0xFF for j in range(64)), 1, 1
            txt = f"{cid:03X}##1{data.hex().upper()}"
        elif k == 4:
            cid, data, fd, brs = (0x1ABCDE0 + i) | EFF, bytes((7 * j) & 0xFF for j in range(12)), 1, 0
            txt = f"{cid & 0x1FFFFFFF:08X}##0{data.hex().upper()}"
        else:
            cid, data, fd, brs = 0x7FF, b"\x01" * 8, 0, 0
            txt = f"7FF#{data.hex().upper()}"
        out.append((ut, iface, cid, data, fd, brs))
        lines.append(f"({ut // 1000000}.{ut % 1000000:06d}) {iface} {txt}\n")
    return out, "".join(lines)


def listen(stop, got):
    socks = list(rx.values())
    names = {s.fileno(): n for n, s in rx.items()}
    while not stop.is_set():
        r, _, _ = select.select(socks, [], [], 0.05)
        for s in r:
            b = s.recv(72)
            t = time.monotonic_ns()
            if len(b) == 16:
                cid, dlc = struct.unpack_from("=IB", b)
                got.append((names[s.fileno()], cid, bytes(b[8:8 + dlc]) if not cid & RTR else b"", 0, 0, t))
            else:
                cid, ln, flags = struct.unpack_from("=IBB", b)
                got.append((names[s.fileno()], cid, bytes(b[8:8 + ln]), 1, flags & 1, t))


def play(args, speed):
    got, stop = [], threading.Event()
    th = threading.Thread(target=listen, args=(stop, got), daemon=True)
    th.start()
    time.sleep(0.2)
    p = subprocess.run([HILKIT, "replay", "play", LOG, "--speed", str(speed)] + args, capture_output=True, text=True,
                       timeout=120)
    sys.stdout.write(p.stdout + p.stderr)
    time.sleep(0.5)
    stop.set()
    th.join()
    check(p.returncode == 0, "hilkit replay play exits 0")
    return got


def timing(got, ref, speed):
    n = min(len(got), len(ref))
    err = [abs((got[i][5] - got[0][5]) * 1e-9 - (ref[i][0] - ref[0][0]) * 1e-6 / speed) for i in range(n)]
    gap = [abs((got[i][5] - got[i - 1][5]) * 1e-9 - (ref[i][0] - ref[i - 1][0]) * 1e-6 / speed) for i in range(1, n)]
    s = sorted(gap)
    print(f"timing x{speed:g} ({n} frames): inter-frame error mean {sum(gap) / len(gap) * 1e3:.3f} ms, "
          f"p99 {s[min(len(s) - 1, int(0.99 * len(s)))] * 1e3:.3f} ms, max {max(gap) * 1e3:.3f} ms; "
          f"from the first frame max {max(err) * 1e3:.3f} ms", flush=True)


ref, text = frames()
LOG = os.path.join(WORK, "frames.log")
with open(LOG, "w") as f:
    f.write(text)

got = play(["--can-map", "can0=vcan0", "--can-map", "can1=vcan1"], 2)
want = [("vcan0" if i == "can0" else "vcan1", c, d, fd, brs) for _, i, c, d, fd, brs in ref]
check(len(got) == len(want), f"--can-map: {len(got)} frames received of {len(want)}")
for name in ("vcan0", "vcan1"):
    g = [x[:5] for x in got if x[0] == name]
    w = [x for x in want if x[0] == name]
    check(g == w, f"--can-map: {name} got its frames (id, flags, bytes) in the log's order")
timing(got, ref, 2)

got = play(["--can", "vcan0"], 1)
check([x[1:5] for x in got] == [x[2:6] for x in ref] and all(x[0] == "vcan0" for x in got),
      f"--can vcan0: {len(got)} of {len(ref)} frames, all on vcan0, in the log's order")
timing(got, ref, 1)
print("FAILED: " + "; ".join(fails) if fails else "all checks passed", flush=True)
sys.exit(1 if fails else 0)
