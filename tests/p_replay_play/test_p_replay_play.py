"""test_p_replay_play.py CASE PORT - `hilkit replay play` against an independent subscriber.

A real run is recorded (`hilkit run servo --lcm on --url memq:// --log`, real-time pacing: 2530
events over 2.5 s of log time), then re-published onto udpm (in the network namespace of
tests/support/hk_netns.sh, on a port of the case's own) and received by a subscriber written
with LCM's Python bindings. The reference is LCM's own Python reader of the log (lcm.EventLog):
every event must arrive, in order, with the same bytes. The timing error against the log's
timing divided by the speed is printed (never asserted beyond a very loose bound).

Cases: x1, x10, filter_remap, seek (--start/--end), gap (kept and shortened, on a log written
with lcm.EventLog), loop (SIGINT after three passes), pty_step (pause and step keys through a
pseudo-terminal: nothing skipped), pty_seek (seek back restarts), pty_quit (q and SIGTERM
restore the terminal).
Environment (CMakeLists.txt): HK_HILKIT, HK_PYTHONPATH (generated hilkit types), HK_WORK.
"""
import os
import pty
import signal
import subprocess
import sys
import termios
import threading
import time

import lcm

sys.path.insert(0, os.environ["HK_PYTHONPATH"])
from hilkit import outputs_t  # noqa: E402

HILKIT = os.environ["HK_HILKIT"]
CASE, PORT = sys.argv[1], int(sys.argv[2])
WORK = os.path.join(os.environ["HK_WORK"], CASE)
os.makedirs(WORK, exist_ok=True)
URL = f"udpm://239.255.76.67:{PORT}?ttl=0"
fails = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        fails.append(what)


def read_log(path):
    return [(e.channel, bytes(e.data), e.timestamp) for e in lcm.EventLog(path, "r")]


def record():
    path = os.path.join(WORK, "servo.lcm")
    subprocess.run([HILKIT, "run", "servo", "--lcm", "on", "--url", "memq://", "--log", path, "--t", "2.5",
                    "--start-timeout", "0"], check=True, stdout=subprocess.DEVNULL, timeout=60)
    ev = read_log(path)
    print(f"recorded {len(ev)} events over {(ev[-1][2] - ev[0][2]) * 1e-6:.3f} s of log time", flush=True)
    check(len(ev) > 2000, "the recording holds a few thousand events")
    return path, ev


class Sub:
    """An independent subscriber: every message on every channel, with its arrival time."""

    def __init__(self):
        self.lc = lcm.LCM(URL + "&recv_buf_size=8388608")
        self.got = []
        s = self.lc.subscribe(".*", lambda ch, data: self.got.append((ch, bytes(data), time.monotonic_ns())))
        s.set_queue_capacity(1000000)  # LCM drops beyond 30 queued messages by default
        self.run = True
        self.t = threading.Thread(target=self.loop, daemon=True)
        self.t.start()

    def loop(self):
        while self.run:
            self.lc.handle_timeout(20)

    def settle(self, quiet_s=0.5):
        """Wait until nothing has arrived for quiet_s, then stop."""
        n = -1
        while n != len(self.got):
            n = len(self.got)
            time.sleep(quiet_s)
        self.run = False
        self.t.join()
        return self.got


def same(got, ref, what):
    gs = [(c, d) for c, d, _ in got]
    rs = [(c, d) for c, d, _ in ref]
    check(len(gs) == len(rs), f"{what}: {len(gs)} received of {len(rs)}")
    bad = next((i for i, (a, b) in enumerate(zip(gs, rs)) if a != b), None)
    check(bad is None, f"{what}: channel, payload bytes and order equal to lcm.EventLog's"
          + ("" if bad is None else f" (first difference at {bad})"))


def pct(v, q):
    s = sorted(v)
    return s[min(len(s) - 1, int(q * len(s)))]


def timing(got, ref, speed, what):
    """The arrival times against the log's times / speed: from the first event, and between neighbours."""
    n = min(len(got), len(ref))
    if n < 2:
        return
    rx0, lg0 = got[0][2], ref[0][2]
    abs_err = [abs((got[i][2] - rx0) * 1e-9 - (ref[i][2] - lg0) * 1e-6 / speed) for i in range(n)]
    gap_err = [abs((got[i][2] - got[i - 1][2]) * 1e-9 - (ref[i][2] - ref[i - 1][2]) * 1e-6 / speed)
               for i in range(1, n)]
    span_rx = (got[n - 1][2] - rx0) * 1e-9
    span_log = (ref[n - 1][2] - lg0) * 1e-6 / speed
    ms = 1e3
    print(f"timing {what} x{speed:g}: {n} messages, span {span_rx:.4f} s received vs {span_log:.4f} s expected", flush=True)
    print(f"  inter-message error: mean {sum(gap_err) / len(gap_err) * ms:.3f} ms, p99 {pct(gap_err, 0.99) * ms:.3f} ms, "
          f"max {max(gap_err) * ms:.3f} ms", flush=True)
    print(f"  error from the first message: mean {sum(abs_err) / n * ms:.3f} ms, p99 {pct(abs_err, 0.99) * ms:.3f} ms, "
          f"max {max(abs_err) * ms:.3f} ms", flush=True)
    # very loose sanity only (a loaded machine, sanitizers): absolute deadlines never run early,
    # and nothing is seconds late
    check(span_rx > 0.9 * span_log - 0.05, f"{what}: the playback is not faster than the log / speed")
    check(max(abs_err) < 2.0, f"{what}: no message more than 2 s off its time (sanity bound)")


def play(args, timeout=60):
    p = subprocess.run([HILKIT, "replay", "play"] + args + ["--url", URL], capture_output=True, text=True,
                       timeout=timeout)
    sys.stdout.write(p.stdout)
    sys.stdout.write(p.stderr)
    return p


def case_speed(speed):
    path, ref = record()
    sub = Sub()
    time.sleep(0.2)
    p = play([path, "--speed", str(speed)])
    got = sub.settle()
    check(p.returncode == 0, "hilkit replay play exits 0")
    same(got, ref, f"x{speed:g}")
    timing(got, ref, speed, "udpm")
    check("published %d events" % len(ref) in p.stdout, "the summary counts every event")
    dec = [outputs_t.decode(d) for c, d, _ in got if c == "HK_SERVO_OUTPUTS"]
    check(len(dec) == 2500 and all(dec[i].step < dec[i + 1].step for i in range(len(dec) - 1)),
          "OUTPUTS decode with the generated type, steps increasing")


def case_filter_remap():
    path, ref = record()
    sub = Sub()
    time.sleep(0.2)
    p = play([path, "--speed", "10", "--channel", "HK_SERVO_(OUTPUTS|STATUS)", "--remap",
              "HK_SERVO_OUTPUTS=REPLAY_OUT"])
    got = sub.settle()
    check(p.returncode == 0, "hilkit replay play exits 0")
    want = [("REPLAY_OUT" if c == "HK_SERVO_OUTPUTS" else c, d, t) for c, d, t in ref
            if c in ("HK_SERVO_OUTPUTS", "HK_SERVO_STATUS")]
    check({c for c, _, _ in got} == {"REPLAY_OUT", "HK_SERVO_STATUS"}, "only the selected channels, under the new names")
    same(got, want, "filter+remap")
    check(all(outputs_t.decode(d).step >= 0 for c, d, _ in got if c == "REPLAY_OUT"), "REPLAY_OUT decodes as outputs_t")
    check("-> REPLAY_OUT" in p.stdout, "the summary shows the remap")


def case_seek():
    path, ref = record()
    t0 = ref[0][2]
    want = [e for e in ref if 1000000 <= e[2] - t0 <= 2000000]
    sub = Sub()
    time.sleep(0.2)
    p = play([path, "--speed", "10", "--start", "1", "--end", "2"])
    got = sub.settle()
    check(p.returncode == 0, "hilkit replay play exits 0")
    same(got, want, "--start 1 --end 2")
    timing(got, want, 10, "seek")


def gap_log():
    path = os.path.join(WORK, "gap.lcm")
    log = lcm.EventLog(path, "w", overwrite=True)
    t = 1_700_000_000_000_000
    ref = []
    for i in range(40):
        ut = t + i * 10000 + (1_500_000 if i >= 20 else 0)
        data = bytes([i]) * (i + 1)
        log.write_event(ut, "GAP_A" if i % 2 else "GAP_B", data)
        ref.append(("GAP_A" if i % 2 else "GAP_B", data, ut))
    log.close()
    return path, ref


def case_gap():
    path, ref = gap_log()
    for extra, word in (([], "kept"), (["--shorten-gaps", "--max-gap", "0.5"], "shortened")):
        sub = Sub()
        time.sleep(0.2)
        w0 = time.monotonic()
        p = play([path] + extra)
        wall = time.monotonic() - w0
        got = sub.settle()
        check(p.returncode == 0, "hilkit replay play exits 0")
        check("gap of 1.5 s at t = 0.2 s" in p.stderr and word in p.stderr, f"the gap is announced ({word})")
        check("gaps longer than" in p.stdout and f"1 ({word})" in p.stdout, f"the summary counts the gap ({word})")
        same(got, ref, f"gap {word}")
        print(f"gap {word}: playback took {wall:.3f} s (log 1.890 s; shortened to --max-gap 0.5: 0.890 s)", flush=True)
        timing(got, ref, 1, f"gap {word}") if word == "kept" else None


def case_loop():
    path, ref = gap_log()
    ref = ref[:20]  # the first 0.19 s: --end cuts before the gap
    sub = Sub()
    time.sleep(0.2)
    proc = subprocess.Popen([HILKIT, "replay", "play", path, "--loop", "--end", "0.5", "--url", URL],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t_end = time.monotonic() + 20
    while len(sub.got) < 3 * len(ref) + 5 and time.monotonic() < t_end:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=10)
    sys.stdout.write(out + err)
    got = sub.settle()
    check(proc.returncode == 0, "SIGINT ends the loop with exit 0 and a summary")
    check("pass(es)" in out, "the summary is printed")
    n = len(got)
    cyc = [ref[i % len(ref)] for i in range(n)]
    check(n >= 3 * len(ref), f"three passes and more arrived ({n} messages)")
    same(got, cyc, "--loop")


class Pty:
    """hilkit replay play --interactive on a pseudo-terminal, its output drained."""

    def __init__(self, args):
        self.m, self.s = pty.openpty()
        self.saved = termios.tcgetattr(self.s)
        self.p = subprocess.Popen([HILKIT, "replay", "play"] + args + ["--interactive", "--url", URL],
                                  stdin=self.s, stdout=self.s, stderr=self.s, start_new_session=True)
        self.out = b""
        threading.Thread(target=self.drain, daemon=True).start()

    def drain(self):
        while True:
            try:
                b = os.read(self.m, 4096)
            except OSError:
                return
            if not b:
                return
            self.out += b

    def key(self, k, after=0.25):
        os.write(self.m, k)
        time.sleep(after)

    def wait(self, timeout=60):
        rc = self.p.wait(timeout=timeout)
        time.sleep(0.2)
        restored = termios.tcgetattr(self.s)[3] & (termios.ICANON | termios.ECHO) == termios.ICANON | termios.ECHO
        text = self.out.decode(errors="replace")
        print(text.replace("\r", "\n")[-1500:], flush=True)
        return rc, text, restored


def case_pty_step():
    path, ref = record()
    sub = Sub()
    time.sleep(0.2)
    t = Pty([path])
    time.sleep(0.4)
    t.key(b" ", 0.6)  # pause
    n0 = len(sub.got)
    for _ in range(5):
        t.key(b"s", 0.15)
    time.sleep(0.3)
    n1 = len(sub.got)
    for _ in range(3):
        t.key(b".", 0.15)
    time.sleep(0.3)
    n2 = len(sub.got)
    print(f"paused after {n0} messages; 5 steps -> {n1}, 3 more -> {n2}", flush=True)
    check(0 < n0 < len(ref), "the pause held the playback part way")
    check(n1 == n0 + 5 and n2 == n1 + 3, "each step published exactly one event")
    same(sub.got[:n2], ref[:n2], "paused and stepped prefix")
    t.key(b"+")
    t.key(b"+")
    t.key(b" ")  # resume at x4
    rc, text, restored = t.wait()
    got = sub.settle()
    check(rc == 0, "the session ends at the end of the log with exit 0")
    check("PAUSED" in text and "x4" in text, "the status line showed PAUSED and the speed")
    check(f"published {len(ref)} events (8 stepped)" in text, "the summary counts the steps")
    check(restored, "the terminal's canonical mode and echo are restored")
    same(got, ref, "pause/step session: nothing skipped, nothing repeated")


def case_pty_seek():
    path, ref = record()
    sub = Sub()
    time.sleep(0.2)
    t = Pty([path])
    time.sleep(1.2)
    t.key(b"\x1b[D", 0)  # left arrow: back 5 s, i.e. to the start
    rc, text, restored = t.wait()
    got = sub.settle()
    k = len(got) - len(ref)
    print(f"seek back after {k} messages", flush=True)
    check(rc == 0 and restored, "exit 0, terminal restored")
    check(0 < k < len(ref), "the seek came part way")
    same(got[:k], ref[:k], "before the seek")
    same(got[k:], ref, "after seeking back: the whole log again")
    sub = Sub()
    time.sleep(0.2)
    t = Pty([path])
    time.sleep(0.5)
    t.key(b"/", 0)  # forward 5 s: past the end
    rc, text, restored = t.wait()
    got = sub.settle()
    print(f"seek forward past the end after {len(got)} messages", flush=True)
    check(rc == 0 and restored and len(got) < len(ref), "seek forward skips to the end")
    same(got, ref[:len(got)], "before the forward seek")


def case_pty_quit():
    path, ref = record()
    sub = Sub()
    time.sleep(0.2)
    t = Pty([path, "--speed", "0.25"])
    time.sleep(0.8)
    t.key(b"q", 0)
    rc, text, restored = t.wait(10)
    check(rc == 0 and restored, "q: exit 0, terminal restored")
    t = Pty([path, "--speed", "0.25"])
    time.sleep(0.8)
    t.p.send_signal(signal.SIGTERM)
    rc, text, restored = t.wait(10)
    check(rc == 0 and restored, "SIGTERM: exit 0, terminal restored")
    check("replay play:" in text, "the summary is printed after SIGTERM")
    got = sub.settle()
    check(0 < len(got) < 2 * len(ref), "part of the log went out in both sessions")


cases = {"x1": lambda: case_speed(1), "x10": lambda: case_speed(10), "filter_remap": case_filter_remap,
         "seek": case_seek, "gap": case_gap, "loop": case_loop, "pty_step": case_pty_step,
         "pty_seek": case_pty_seek, "pty_quit": case_pty_quit}
print(f"case {CASE}, {URL}, network namespace: {os.environ.get('HK_NETNS', '?')}", flush=True)
cases[CASE]()
print("FAILED: " + "; ".join(fails) if fails else "all checks passed", flush=True)
sys.exit(1 if fails else 0)
