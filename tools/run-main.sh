#!/usr/bin/env bash
# run-main.sh - the main job: install what is missing, build (double preset), then run the servo
# plant (DC motor, 10:1 gear, elastic shaft, load with LuGre friction, 4096-count encoder) in
# real time at 1 kHz I/O with its LCM port, closed by the C PID position controller
# (tools/controllers/hk_pid_servo) in a process of its own over LCM, for HK_T seconds
# (default 5). Prints the tracking error, the TET statistics, the overruns and the log's path
# (an LCM event log: lcm-logplayer, Python lcm.EventLog).
#
# LCM traffic stays on this machine (udpm ttl=0). Where the machine has no route for the
# multicast group, both processes run in a network namespace of their own with multicast on
# loopback (tests/support/hk_netns.sh); HK_NETNS=1 forces that, HK_NETNS=0 forbids it.
# Extra arguments go to `hilkit run`, e.g. tools/run-main.sh --pace lockstep --io-rate 500.
# HK_PLANT=NAME runs another plant as a batch run to NAME.csv (no controller), as before.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
cmake --preset double >/dev/null
plant=${HK_PLANT:-servo}
if [ "$plant" != servo ]; then
  cmake --build --preset double --target hilkit
  ./build/double/tools/hilkit/hilkit run "$plant" --every 10 --out "$plant.csv" "$@"
  echo "wrote $plant.csv ($(wc -l <"$plant.csv") lines); last row:"
  tail -n 1 "$plant.csv"
  exit 0
fi
cmake --build --preset double --target hilkit hk_pid_servo >/dev/null
t=${HK_T:-5}
log=$PWD/servo.lcmlog
bin=$PWD/build/double
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

wrap=()
case ${HK_NETNS:-auto} in
  1) wrap=(tests/support/hk_netns.sh) ;;
  0) ;;
  *) ip route get 239.255.76.67 >/dev/null 2>&1 || wrap=(tests/support/hk_netns.sh) ;;
esac
[ ${#wrap[@]} -eq 0 ] || echo "run-main.sh: no multicast route here: plant and controller in a network namespace of their own"

# the controller first (the plant waits for its first command), then the plant; both by pid
cat >"$out/pair.sh" <<EOF
set -u
"$bin/tools/controllers/hk_pid_servo" --t $t --quiet >"$out/ctl.txt" 2>"$out/ctl.err" &
c=\$!
"$bin/tools/hilkit/hilkit" run servo --lcm --t $t --log "$log" $* >"$out/plant.txt" 2>"$out/plant.err"
rc=\$?
wait \$c
exit \$rc
EOF
echo "run-main.sh: servo in real time for $t s with the C PID controller over LCM ..."
rc=0
"${wrap[@]}" bash "$out/pair.sh" || rc=$?
grep -v "^$" "$out/plant.err" | sed 's/^/  /' >&2 || true
if [ $rc -ne 0 ]; then
  echo "run-main.sh: the plant failed (exit $rc):" >&2
  cat "$out/plant.txt" "$out/ctl.err" >&2
  exit $rc
fi
kv() { sed -n "s/.*[ :]$1=\([^ ]*\).*/\1/p" "$out/ctl.txt" | tail -n 1; }
echo
echo "plant:"
sed 's/^/  /' "$out/plant.txt"
echo "controller (hk_pid_servo, kp $(kv kp) ki $(kv ki) kd $(kv kd)): step to 1 rad at t = 0.1 s"
echo "  tracking error: RMS $(kv rms_e) rad over the run, max $(kv max_e_settled) rad once settled, final $(kv final_e) rad"
echo "  step response: rise $(kv rise_s) s, overshoot $(kv overshoot_pct) %, 2 % settling $(kv settle_s) s; $(kv periods) periods answered"
echo "log: $log ($(stat -c %s "$log") bytes)"
