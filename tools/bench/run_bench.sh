#!/usr/bin/env bash
# run_bench.sh - build hk_bench, count instructions per step with callgrind, time every variant,
# print the checks and one markdown table.
#
#   tools/bench/run_bench.sh [BUILD_DIR]
#
# Without BUILD_DIR: cmake --preset double (build/double), then builds hk_bench there. With
# BUILD_DIR: a configured build directory of any scalar build (one not configured yet gets the
# double preset); only hk_bench and what it links are built.
# Environment: REPS (default 7) and STEPS (default 1000000) for the time table; N1, N2 (default
# 2000, 6000) the two step counts whose difference gives instructions per step; OUT (default
# BUILD_DIR/hk_bench_report.md) where the report is also written.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)

if [ $# -ge 1 ]; then
  bdir=$1
  if [ ! -f "$bdir/CMakeCache.txt" ]; then
    # not configured yet: the double preset, in that directory
    (cd "$root" && cmake --preset double -B "$bdir" >/dev/null)
  fi
else
  (cd "$root" && cmake --preset double >/dev/null)
  bdir=$root/build/double
fi
cmake --build "$bdir" --target hk_bench >/dev/null
bench=$bdir/tools/bench/hk_bench
[ -x "$bench" ] || { echo "run_bench.sh: $bench was not built" >&2; exit 1; }

reps=${REPS:-7}
steps=${STEPS:-1000000}
n1=${N1:-2000}
n2=${N2:-6000}
out=${OUT:-$bdir/hk_bench_report.md}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
irfile=$tmp/ir.txt
: >"$irfile"

# ---- instructions per step: callgrind, counted inside the step function only ----
cg_note="instructions: valgrind not found, not counted"
if command -v valgrind >/dev/null 2>&1; then
  cg_note="instructions: $(valgrind --version) --tool=callgrind --toggle-collect=FUNC, (Ir(N=$n2) - Ir(N=$n1)) / $((n2 - n1))"
  "$bench" --list | while read -r id func; do
    irs=()
    for n in "$n1" "$n2"; do
      f=$tmp/cg.$id.$n
      valgrind --tool=callgrind --toggle-collect="$func" --callgrind-out-file="$f" \
        "$bench" --callgrind "$id" "$n" >/dev/null 2>"$tmp/vg.log" || {
        echo "run_bench.sh: callgrind run of $id failed:" >&2
        cat "$tmp/vg.log" >&2
        exit 1
      }
      irs+=("$(awk '/^totals:/ {print $2}' "$f")")
    done
    awk -v id="$id" -v a="${irs[0]}" -v b="${irs[1]}" -v n1="$n1" -v n2="$n2" \
      'BEGIN { printf "%s %.1f\n", id, (b - a) / (n2 - n1) }' >>"$irfile"
  done
fi

# ---- checks and the time table (all variants in one process) ----
{
  echo "hk_bench via tools/bench/run_bench.sh $bdir on $(uname -m), $(nproc) cores, $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "$cg_note"
  echo
  "$bench" --ir "$irfile" --reps "$reps" --steps "$steps"
} | tee "$out"
echo
echo "(written to $out)"
