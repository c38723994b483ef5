#!/usr/bin/env bash
# run_rt_bench.sh [SECONDS] - the real-time figures of the main job, printed, never asserted:
#   a. the LCM round trip plant -> controller -> plant (`hilkit run servo --lcm on --pace
#      lockstep` closed by hk_pid_servo) beside the minimal liblcm ping-pong between two
#      processes (tools/bench/lcm/hk_lcm_pingpong) run right before and after it in the same
#      network namespace, and their ratio; with the breakdown (hk_lcm_rtt_probe: the same run
#      polling the mailbox every 20 us as before the wait on the command eventfd, spinning on
#      it, the RT thread at normal priority; hk_lcm_hops: the port's in-process hops alone);
#   b. the executive's wake-up latency (ports/posix hk_px_bench, 1 kHz) beside cyclictest at
#      the same period, one after the other (never concurrently: on two cores each would be
#      the other's noise); both SCHED_FIFO 80, mlockall, /dev/cpu_dma_latency held at 0,
#      neither pinned;
#   c. the highest I/O rate (1, 2, 5, 10, 20 kHz) at which the servo's overruns over SECONDS
#      are no more than cyclictest's late wake-ups (latency > period) at the same period, run
#      right after it: `hilkit run servo --lcm off --pace realtime --io-rate R` (no
#      controller: the executive and the plant alone), 20 kHz with --h 5e-5;
#   d. TET p99 against a fifth of the period at 1 kHz (from c's 1 kHz run and from b).
# SECONDS (default 60) is the length of every real-time run (b and c; the final figures are
# taken at 60 s, a shorter one is a quick look). The lockstep runs (a) have a fixed count:
# N_RTT (default 20000) round trips each. The 1-minute load average is printed with each figure
# (the machine is shared: latency figures taken under load are worth little); with
# HK_BENCH_MAXLOAD=L every section first waits (up to HK_BENCH_WAIT s, default 600) for the
# load to fall below L.
# Installs what it needs (tools/deps.sh, rt-tests for cyclictest; apt-get, idempotent) and
# builds the double preset's targets in build/double, or in BUILD_DIR when set (a directory not
# configured yet gets the double preset). Needs root for SCHED_FIFO, mlockall and the network
# namespace (without them the figures are taken anyway and the warnings say what was refused).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
secs=${1:-60}
case $secs in '' | *[!0-9]*) echo "run_rt_bench.sh: SECONDS must be a whole number of seconds" >&2; exit 2 ;; esac
[ "$secs" -ge 1 ] || { echo "run_rt_bench.sh: SECONDS must be >= 1" >&2; exit 2; }
n_rtt=${N_RTT:-20000}

# ---- install and build ----
bash "$root/tools/deps.sh"
if ! dpkg-query -W -f='${Status}' rt-tests 2>/dev/null | grep -q "install ok installed"; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "run_rt_bench.sh: installing rt-tests (cyclictest)" >&2
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q >/dev/null
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends rt-tests >/dev/null
fi
if [ -n "${BUILD_DIR:-}" ]; then
  bdir=$BUILD_DIR
  [ -f "$bdir/CMakeCache.txt" ] || (cd "$root" && cmake --preset double -B "$bdir" >/dev/null)
else
  (cd "$root" && cmake --preset double >/dev/null)
  bdir=$root/build/double
fi
targets=(hilkit hk_pid_servo hk_px_bench hk_lcm_pingpong hk_lcm_rtt_probe hk_lcm_hops)
cmake --build "$bdir" --target "${targets[@]}" >/dev/null
hilkit=$bdir/tools/hilkit/hilkit
ctl=$bdir/tools/controllers/hk_pid_servo
pxb=$bdir/ports/posix/hk_px_bench
lb=$bdir/tools/bench/lcm
for x in "$hilkit" "$ctl" "$pxb" "$lb/hk_lcm_pingpong" "$lb/hk_lcm_rtt_probe" "$lb/hk_lcm_hops"; do
  [ -x "$x" ] || { echo "run_rt_bench.sh: $x was not built" >&2; exit 1; }
done
command -v cyclictest >/dev/null || { echo "run_rt_bench.sh: cyclictest not found" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows=$tmp/rows
: >"$rows"

load1() { cut -d' ' -f1 /proc/loadavg; }
wait_quiet() {
  [ -n "${HK_BENCH_MAXLOAD:-}" ] || return 0
  local waited=0 max=${HK_BENCH_WAIT:-600}
  while awk -v l="$(load1)" -v m="$HK_BENCH_MAXLOAD" 'BEGIN { exit !(l >= m) }'; do
    [ "$waited" -ge "$max" ] && { echo "  (load $(load1) still >= $HK_BENCH_MAXLOAD after ${max} s: measuring anyway)"; return 0; }
    sleep 10
    waited=$((waited + 10))
  done
}
# row FIGURE VALUE LOAD COMMAND: one line of the final table
row() { printf '%s\t%s\t%s\t%s\n' "$1" "$2" "$3" "$4" >>"$rows"; }
# value of key K in a key=value line
kv() { sed -n "s/.*[ :]$1=\([^ ]*\).*/\1/p" | tail -n 1; }
# hilkit's "... p50 0.0890 ms, p99 0.2410 ms, max 4.4123 ms" -> us
ms_us() { awk -v v="$1" 'BEGIN { printf "%.1f", v * 1000 }'; }
field_after() { # field_after FILE PATTERN WORD: the number after WORD on the line matching PATTERN
  awk -v pat="$2" -v w="$3" '$0 ~ pat { for (i = 1; i < NF; i++) if ($i == w) { v = $(i + 1); gsub(/[,;]/, "", v); print v; exit } }' "$1"
}
# cyclictest histogram (-h BINS, us) -> "p50 p99 max late overflows total" (quantiles as the
# executive takes them: the upper edge of the 1 us bin holding the ceil(q n)-th sample, at
# most the max; late: samples >= PERIOD_US us, overflows counted late)
cyc_stats() {
  awk -v per="$2" '
    /^[0-9]+ [0-9]+$/ { b = $1 + 0; c = $2 + 0; cnt[b] = c; n += c; if (b >= per) late += c; if (b > top) top = b; next }
    /# Max Latencies:/ { mx = $4 + 0 }
    /# Histogram Overflows:/ { ov = $4 + 0 }
    END {
      tot = n + ov; late += ov
      split("0.5 0.99", qs, " ")
      for (k = 1; k <= 2; k++) {
        want = int(qs[k] * tot); if (want < qs[k] * tot) want++; if (want < 1) want = 1
        acc = 0; q[k] = mx
        for (b = 0; b <= top; b++) { acc += cnt[b]; if (acc >= want) { q[k] = b + 1; break } }
        if (q[k] > mx) q[k] = mx
      }
      printf "%d %d %d %d %d %d\n", q[1], q[2], mx, late, ov, tot
    }' "$1"
}

echo "run_rt_bench.sh: $(uname -srm), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ), SECONDS $secs, build $bdir"
echo "  cpuidle $(cat /sys/devices/system/cpu/cpuidle/current_driver 2>/dev/null || echo '?'), load now $(load1)"
echo

# ---- a. LCM round trip ----
wait_quiet
echo "== a. LCM round trip, lockstep, $n_rtt round trips each (load $(load1)) =="
t_plant=$(awk -v n="$n_rtt" 'BEGIN { printf "%g", n / 1000 }')
cat >"$tmp/a.sh" <<EOF
set -u
cd "$tmp"
pp() { # pp TAG ARGS: a ping-pong
  local tag=\$1; shift
  "$lb/hk_lcm_pingpong" pong >"pong.\$tag.txt" 2>&1 &
  local p=\$!
  echo "load \$(cut -d' ' -f1 /proc/loadavg)" >"pp.\$tag.txt"
  "$lb/hk_lcm_pingpong" ping --n $n_rtt "\$@" >>"pp.\$tag.txt" 2>&1
  kill \$p 2>/dev/null; wait \$p 2>/dev/null
}
plant() { # plant TAG CMD...: the plant (or the probe) closed by hk_pid_servo
  local tag=\$1; shift
  "$ctl" --quiet >"ctl.\$tag.txt" 2>&1 &
  local c=\$!
  echo "load \$(cut -d' ' -f1 /proc/loadavg)" >"plant.\$tag.txt"
  "\$@" >>"plant.\$tag.txt" 2>"plant.\$tag.err"
  kill \$c 2>/dev/null; wait \$c 2>/dev/null
}
pp naive1
pp dma1 --dma on
plant hilkit "$hilkit" run servo --lcm on --pace lockstep --t $t_plant
plant poll20 "$lb/hk_lcm_rtt_probe" --t $t_plant --wait-fd off
plant poll0 "$lb/hk_lcm_rtt_probe" --t $t_plant --wait-fd off --poll 0
plant rtprio0 "$lb/hk_lcm_rtt_probe" --t $t_plant --rt-priority 0
pp dma2 --dma on
pp naive2
EOF
netns=$root/tests/support/hk_netns.sh
bash "$netns" bash "$tmp/a.sh"
for m in kick fdwait spin; do
  "$lb/hk_lcm_hops" --mode "$m" --t 5 >"$tmp/hops.$m.txt" 2>&1 || true
done
pl_load=$(sed -n 's/^load //p' "$tmp/plant.hilkit.txt")
pl_line=$(grep "lockstep round trip" "$tmp/plant.hilkit.txt" || true)
if [ -z "$pl_line" ]; then
  echo "  the lockstep plant run failed:"; cat "$tmp/plant.hilkit.txt" "$tmp/plant.hilkit.err"
  pl50=nan pl99=nan plmax=nan
else
  pl50=$(ms_us "$(echo "$pl_line" | sed 's/.*p50 \([0-9.]*\) ms.*/\1/')")
  pl99=$(ms_us "$(echo "$pl_line" | sed 's/.*p99 \([0-9.]*\) ms.*/\1/')")
  plmax=$(ms_us "$(echo "$pl_line" | sed 's/.*max \([0-9.]*\) ms.*/\1/')")
fi
echo "  plant (hilkit run servo --lcm on --pace lockstep --t $t_plant, hk_pid_servo; load $pl_load):"
echo "    round trip p50 $pl50  p99 $pl99  max $plmax us   [$(grep '^commands' "$tmp/plant.hilkit.txt" | cut -d';' -f1)]"
pr20=$(grep '^hk_lcm_rtt_probe:' "$tmp/plant.poll20.txt" || true)
echo "  the same run polling the mailbox every 20 us instead of asleep on the command eventfd (hk_lcm_rtt_probe --wait-fd off; load $(sed -n 's/^load //p' "$tmp/plant.poll20.txt")):"
echo "    round trip p50 $(echo "$pr20" | kv p50_us)  p99 $(echo "$pr20" | kv p99_us)  max $(echo "$pr20" | kv max_us) us"
pr=$(grep '^hk_lcm_rtt_probe:' "$tmp/plant.poll0.txt" || true)
echo "  the same run spinning on the mailbox (hk_lcm_rtt_probe --wait-fd off --poll 0; load $(sed -n 's/^load //p' "$tmp/plant.poll0.txt")):"
echo "    round trip p50 $(echo "$pr" | kv p50_us)  p99 $(echo "$pr" | kv p99_us)  max $(echo "$pr" | kv max_us) us"
pr0=$(grep '^hk_lcm_rtt_probe:' "$tmp/plant.rtprio0.txt" || true)
echo "  the same run with the real-time thread at normal priority (hk_lcm_rtt_probe --rt-priority 0; load $(sed -n 's/^load //p' "$tmp/plant.rtprio0.txt")):"
echo "    round trip p50 $(echo "$pr0" | kv p50_us)  p99 $(echo "$pr0" | kv p99_us)  max $(echo "$pr0" | kv max_us) us"
declare -A P50 P99 PMAX PLOAD
for t in naive1 dma1 dma2 naive2; do
  l=$(grep '^hk_lcm_pingpong: n=' "$tmp/pp.$t.txt" || true)
  P50[$t]=$(echo "$l" | kv p50_us); P99[$t]=$(echo "$l" | kv p99_us); PMAX[$t]=$(echo "$l" | kv max_us)
  PLOAD[$t]=$(sed -n 's/^load //p' "$tmp/pp.$t.txt")
  echo "  ping-pong $t (hk_lcm_pingpong ping --n $n_rtt$([ "${t#dma}" != "$t" ] && echo ' --dma on'); load ${PLOAD[$t]}): p50 ${P50[$t]:-?}  p99 ${P99[$t]:-?}  max ${PMAX[$t]:-?} us"
done
ratio() { awk -v a="$1" -v b="$2" -v c="$3" 'BEGIN { m = (b + c) / 2; if (m > 0 && a == a + 0) printf "%.2f", a / m; else print "?" }'; }
r50n=$(ratio "$pl50" "${P50[naive1]:-0}" "${P50[naive2]:-0}")
r99n=$(ratio "$pl99" "${P99[naive1]:-0}" "${P99[naive2]:-0}")
r50d=$(ratio "$pl50" "${P50[dma1]:-0}" "${P50[dma2]:-0}")
r99d=$(ratio "$pl99" "${P99[dma1]:-0}" "${P99[dma2]:-0}")
echo "  ratio plant / ping-pong (mean of before and after): naive p50 $r50n, p99 $r99n; with /dev/cpu_dma_latency held as the plant holds it: p50 $r50d, p99 $r99d"
echo "  the port's in-process hops alone (hk_lcm_hops, servo lockstep, no network, 5 s each):"
for m in kick fdwait spin; do grep -E "^  (round|hop|disc)" "$tmp/hops.$m.txt" | sed "s/^/    $m /"; done
row "a plant round trip p50 / p99 [us]" "$pl50 / $pl99" "$pl_load" "hilkit run servo --lcm on --pace lockstep --t $t_plant + hk_pid_servo"
row "a ping-pong naive p50 / p99 [us] (before; after)" "${P50[naive1]} / ${P99[naive1]}; ${P50[naive2]} / ${P99[naive2]}" "${PLOAD[naive1]}; ${PLOAD[naive2]}" "hk_lcm_pingpong ping --n $n_rtt"
row "a ping-pong dma 0 p50 / p99 [us] (before; after)" "${P50[dma1]} / ${P99[dma1]}; ${P50[dma2]} / ${P99[dma2]}" "${PLOAD[dma1]}; ${PLOAD[dma2]}" "hk_lcm_pingpong ping --n $n_rtt --dma on"
row "a ratio plant / ping-pong p50, p99 (naive; dma 0)" "$r50n, $r99n; $r50d, $r99d" "$pl_load" "(aim: within 1.2)"
row "a plant, polling every 20 us: p50 / p99 [us]" "$(echo "$pr20" | kv p50_us) / $(echo "$pr20" | kv p99_us)" "$(sed -n 's/^load //p' "$tmp/plant.poll20.txt")" "hk_lcm_rtt_probe --t $t_plant --wait-fd off + hk_pid_servo"
row "a plant, spinning (poll 0): p50 / p99 [us]" "$(echo "$pr" | kv p50_us) / $(echo "$pr" | kv p99_us)" "$(sed -n 's/^load //p' "$tmp/plant.poll0.txt")" "hk_lcm_rtt_probe --t $t_plant --wait-fd off --poll 0 + hk_pid_servo"
row "a plant, RT thread SCHED_OTHER: p50 / p99 [us]" "$(echo "$pr0" | kv p50_us) / $(echo "$pr0" | kv p99_us)" "$(sed -n 's/^load //p' "$tmp/plant.rtprio0.txt")" "hk_lcm_rtt_probe --t $t_plant --rt-priority 0 + hk_pid_servo"
for m in kick fdwait spin; do
  h=$(grep '^hk_lcm_hops: mode' "$tmp/hops.$m.txt" || true)
  row "a hops $m: rtt / kick->awake / seen p50 [us]" "$(echo "$h" | kv rtt_p50_us) / $(echo "$h" | kv hop1_p50_us) / $(echo "$h" | kv disc_p50_us)" "-" "hk_lcm_hops --mode $m --t 5"
done
echo

# ---- b. wake-up latency: executive vs cyclictest, 1 kHz ----
wait_quiet
echo "== b. wake-up latency at 1 kHz, $secs s each, one after the other =="
lb_c=$(load1)
cyclictest -m -p 80 -i 1000 -l $((secs * 1000)) -q -h 5000 >"$tmp/cyc.b.txt" 2>&1 || true
read -r c50 c99 cmax clate cov ctot < <(cyc_stats "$tmp/cyc.b.txt" 1000)
echo "  cyclictest -m -p 80 -i 1000 -l $((secs * 1000)) -q -h 5000 (load $lb_c): p50 $c50  p99 $c99  max $cmax us; late (>= 1 ms) $clate of $ctot"
lb_x=$(load1)
"$pxb" "$secs" 1000 >"$tmp/pxb.txt" 2>&1 || true
x50=$(field_after "$tmp/pxb.txt" '^wake-up latency' p50); x99=$(field_after "$tmp/pxb.txt" '^wake-up latency' p99)
xmax=$(field_after "$tmp/pxb.txt" '^wake-up latency' max)
echo "  hk_px_bench $secs 1000 (load $lb_x): p50 $x50  p99 $x99  max $xmax us; $(awk '/^periods/ { print $1, $2 ",", $3, $4 ",", $5, $6 }' "$tmp/pxb.txt")"
grep '^hk_px_bench:' "$tmp/pxb.txt" | sed 's/^/    /'
row "b cyclictest 1 kHz wake-up p50 / p99 / max [us]" "$c50 / $c99 / $cmax" "$lb_c" "cyclictest -m -p 80 -i 1000 -l $((secs * 1000)) -q -h 5000"
row "b executive 1 kHz wake-up p50 / p99 / max [us]" "$x50 / $x99 / $xmax" "$lb_x" "hk_px_bench $secs 1000"
echo

# ---- c. overruns vs cyclictest's late wake-ups, 1..20 kHz ----
echo "== c. overruns over $secs s per I/O rate (servo, no controller) vs cyclictest late wake-ups =="
echo "  (hilkit's overruns: periods begun in time that ended after the next deadline; a period woken"
echo "   a whole period late is not one: its deadlines are skipped. cyclictest has no execution, so its"
echo "   late wake-ups are all of the second kind: the strict verdict adds the servo's periods woken a"
echo "   period or more late, counted by hk_lcm_rtt_probe --pace realtime --lcm off, the same runner)"
best=none
best_strict=none  # "none": already the lowest rate fails
fail=0
fail_strict=0
for r in 1000 2000 5000 10000 20000; do
  wait_quiet
  per_us=$((1000000 / r))
  hx=()
  [ "$r" -eq 20000 ] && hx=(--h 5e-5)
  hs=${hx[*]:+ ${hx[*]}}
  l_s=$(load1)
  "$hilkit" run servo --lcm off --pace realtime --io-rate "$r" "${hx[@]}" --t "$secs" >"$tmp/rt.$r.txt" 2>"$tmp/rt.$r.err" || true
  ov=$(field_after "$tmp/rt.$r.txt" '^wake-up latency' overruns)
  sk=$(field_after "$tmp/rt.$r.txt" '^wake-up latency' skipped)
  w99=$(ms_us "$(field_after "$tmp/rt.$r.txt" '^wake-up latency' p99)")
  tet99=$(ms_us "$(field_after "$tmp/rt.$r.txt" '^TET per period' p99)")
  l_p=$(load1)
  "$lb/hk_lcm_rtt_probe" --pace realtime --lcm off --io-rate "$r" "${hx[@]}" --t "$secs" >"$tmp/pr.$r.txt" 2>&1 || true
  pl=$(grep '^hk_lcm_rtt_probe: pace=realtime' "$tmp/pr.$r.txt" || true)
  p_late=$(echo "$pl" | kv late); p_ov=$(echo "$pl" | kv overruns); p_sk=$(echo "$pl" | kv skipped)
  l_c=$(load1)
  cyclictest -m -p 80 -i "$per_us" -l $((secs * r)) -q -h 5000 >"$tmp/cyc.$r.txt" 2>&1 || true
  read -r k50 k99 kmax klate kov ktot < <(cyc_stats "$tmp/cyc.$r.txt" "$per_us")
  verdict=no
  # the highest rate such that it and every rate below it pass
  if [ -n "$ov" ] && [ "$ov" -le "$klate" ]; then verdict=yes; [ "$fail" = 1 ] || best=$r; else fail=1; fi
  strict=no
  if [ -n "$p_late" ] && [ $((p_late + p_ov)) -le "$klate" ]; then strict=yes; [ "$fail_strict" = 1 ] || best_strict=$r; else fail_strict=1; fi
  printf '  %5d Hz: hilkit overruns %s, skipped %s, wake p99 %s us, TET p99 %s us (load %s)\n' "$r" "${ov:-?}" "${sk:-?}" "$w99" "$tet99" "$l_s"
  printf '           probe: woken >= %d us late %s, overruns %s, skipped %s, wake p99 %s us (load %s)\n' "$per_us" "${p_late:-?}" "${p_ov:-?}" "${p_sk:-?}" "$(echo "$pl" | kv wake_p99_us)" "$l_p"
  printf '           cyclictest -i %d: late %s of %s, p50 %s, p99 %s, max %s us (load %s)\n' "$per_us" "$klate" "$ktot" "$k50" "$k99" "$kmax" "$l_c"
  printf '           overruns <= late: %s; woken late + overruns <= late: %s\n' "$verdict" "$strict"
  row "c $r Hz: hilkit overruns, skipped" "${ov:-?}, ${sk:-?}" "$l_s" "hilkit run servo --lcm off --pace realtime --io-rate $r$hs --t $secs"
  row "c $r Hz: probe woken late, overruns, skipped" "${p_late:-?}, ${p_ov:-?}, ${p_sk:-?}" "$l_p" "hk_lcm_rtt_probe --pace realtime --lcm off --io-rate $r$hs --t $secs"
  row "c $r Hz: cyclictest late (of samples)" "$klate (of $ktot)" "$l_c" "cyclictest -m -p 80 -i $per_us -l $((secs * r)) -q -h 5000"
  if [ "$r" -eq 1000 ]; then tet1=$tet99; tet1_load=$l_s; fi
done
hz() { if [ "$1" = none ]; then echo "none (the lowest rate fails)"; else echo "$1 Hz"; fi; }
echo "  highest rate at which it and every lower rate pass: overruns <= cyclictest's late wake-ups: $(hz $best); woken late + overruns <= late: $(hz $best_strict)"
row "c highest rate: overruns <= late; + woken late" "$(hz $best); $(hz $best_strict)" "-" "(the rows above)"
echo

# ---- d. TET p99 vs a fifth of the period at 1 kHz ----
xt99=$(field_after "$tmp/pxb.txt" '^TET' p99)
echo "== d. TET p99 at 1 kHz vs period / 5 = 200 us: hilkit (c) $tet1 us (load $tet1_load), hk_px_bench (b) $xt99 us (load $lb_x) =="
row "d TET p99 at 1 kHz [us] (limit 200)" "$tet1 (hilkit); $xt99 (hk_px_bench)" "$tet1_load; $lb_x" "from c's 1 kHz run and b"
echo

# ---- the table ----
echo "== summary (printed, not asserted; load = 1-minute load average when the run started) =="
awk -F'\t' 'BEGIN { printf "| %-52s | %-34s | %-11s | %s\n", "figure", "value", "load", "command"; printf "|%s|%s|%s|%s\n", "------------------------------------------------------", "------------------------------------", "-------------", "------" }
  { printf "| %-52s | %-34s | %-11s | %s\n", $1, $2, $3, $4 }' "$rows"
