"""read_log.py LOG - read a hilkit run's LCM event log with LCM's own Python EventLog and the
lcm-gen Python types (package hilkit), and print what test_p_lcmrun_logs compares with liblcm's
C reader: the event count, the count per channel, the first channel, and the sum of every
OUTPUTS value[0] in log order as float.hex (so the comparison is bit for bit)."""
import sys

import lcm
from hilkit import outputs_t, run_info_t

log = lcm.EventLog(sys.argv[1], "r")
count, per, first, total, last_step = 0, {}, None, 0.0, -1
for ev in log:
    if first is None:
        first = ev.channel
        info = run_info_t.decode(ev.data)
        print("plant=%s build=%s params=%d" % (info.plant, info.build, info.n_param))
    if ev.eventnum != count:
        sys.exit("event %d has number %d" % (count, ev.eventnum))
    count += 1
    per[ev.channel] = per.get(ev.channel, 0) + 1
    if ev.channel.endswith("OUTPUTS"):
        o = outputs_t.decode(ev.data)
        if o.step <= last_step:
            sys.exit("outputs step %d after %d" % (o.step, last_step))
        last_step = o.step
        total += o.value[0]
print("events=%d first=%s sum=%s" % (count, first, total.hex()))
for ch in sorted(per):
    print("channel %s %d" % (ch, per[ch]))
