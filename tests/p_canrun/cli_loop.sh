#!/usr/bin/env bash
# cli_loop.sh - the main program on CAN (inside the QEMU guest, vcan0): `hilkit run servo --can
# vcan0 --lcm off` closed by hk_pid_servo_can in a process of its own, at speed HK_SPEED; passes
# when both exit 0, the controller's final error is within 4 encoder counts, and the plant's
# candump record and LCM event log hold the run. Why 4: the controller's one-count dead zone and
# LuGre stiction leave the load anywhere in the settled band of the lockstep runs (at most 2.4
# counts, tests/p_ctl); in real time, the jitter of the emulated guest and the period of delay
# a CAN loop has decide where it comes to rest (seen: 0.4 to 2.4 counts at t = 1 s).
set -u
work=${HK_WORK:?}/cli_loop
mkdir -p "$work"
rm -f "$work"/*
speed=${HK_SPEED:-0.25}
"$HK_CTL_CAN" --iface vcan0 --t 1 --speed "$speed" --quiet >"$work/ctl.txt" 2>"$work/ctl.err" &
c=$!
for _ in $(seq 100); do grep -q listening "$work/ctl.err" && break; sleep 0.05; done
"$HK_HILKIT" run servo --can vcan0 --lcm off --t 1 --speed "$speed" --can-record "$work/rec.log" \
  --log "$work/run.lcmlog" --rt-priority 0 >"$work/plant.txt" 2>&1
rc=$?
wait $c
crc=$?
cat "$work/plant.txt" "$work/ctl.txt"
[ $rc -eq 0 ] || { echo "cli_loop: hilkit exited $rc"; exit 1; }
[ $crc -eq 0 ] || { echo "cli_loop: hk_pid_servo_can exited $crc"; cat "$work/ctl.err"; exit 1; }
fe=$(sed -n 's/.* final_e=\([^ ]*\).*/\1/p' "$work/ctl.txt")
awk -v e="$fe" 'BEGIN { b = 4 * 6.283185307179586 / 4096; exit !(e != "" && e <= b && -e <= b) }' ||
  { echo "cli_loop: final error '$fe' rad beyond 4 counts"; exit 1; }
lines=$(grep -c '^(' "$work/rec.log")
[ "$lines" -ge 4000 ] || { echo "cli_loop: only $lines frames recorded"; exit 1; }
grep -q "CAN: CAN vcan0: 1000 periods" "$work/plant.txt" || { echo "cli_loop: no CAN summary"; exit 1; }
echo "cli_loop: final error $fe rad, $lines frames recorded, log $(stat -c %s "$work/run.lcmlog") bytes"
