#!/usr/bin/env bash
# One command for the peer comparison of issue 16: liqdem's packing bench (1 and 2 threads) and
# LAMMPS and LIGGGHTS (1 and 2 ranks) on the settled bed, interleaved round by round, and a table
# of the medians and of the median per-round ratios, with the load beside each round.
#
#   bench/compare_peers.sh [N ...]            (default: 20000 50000)
# env: ROUNDS   interleaved rounds (default 3)
#      STEPS    timed steps per run, liqdem and peers alike (default 5000)
#      BUILD    liqdem's build folder (default build)
#      SHUFFLE  shuffle seed for liqdem's bed (default 0: as deposited); REORDER its reorder
#               interval in steps (default 0: never) -- liqdem_packing_bench --shuffle / --reorder
#      and run_peers.sh's PEERS_DIR / PEERS_SCRATCH. liqdem's beds above 5,000 are tiles of settled
#      beds (20,000 = 2 x 2 of 5,000; others 2,000-grain tiles: 50,000 = 5 x 5, 200,000 = 10 x 10),
#      the peers' are LIGGGHTS deposits (run_peers.sh deposits once, then reuses them).
# Threads wait passively (OMP_WAIT_POLICY=passive): on a shared machine spinning loses the CPU.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$repo/build}
rounds=${ROUNDS:-3}
steps=${STEPS:-5000}
sizes=("$@")
((${#sizes[@]})) || sizes=(20000 50000)
bench=$build/bench/liqdem_packing_bench
[[ -x $bench ]] || { echo "compare_peers: no $bench (cmake --build $build --target liqdem_packing_bench)" >&2; exit 2; }
export OMP_WAIT_POLICY=passive

tiles_for() {
  local n=$1
  if ((n <= 5000)); then echo 1
  elif ((n == 20000)); then echo 2
  else python3 -c "import math,sys; t=round(math.sqrt($n/2000)); sys.exit(1) if t*t*2000!=$n else print(t)" ||
    { echo "compare_peers: $n is not 2,000 x a square (or 5,000 / 20,000)" >&2; exit 2; }
  fi
}

records=$(mktemp)
trap 'rm -f "$records"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for n in "${sizes[@]}"; do
    echo "round $r N=$n: load $(awk '{print $1}' /proc/loadavg)" >&2
    echo "load $r $n $(awk '{print $1}' /proc/loadavg)" >> "$records"
    (cd "$build" && "$bench" --sizes "$n" --tiles "$(tiles_for "$n")" --threads 1,2 --steps "$steps" \
       --shuffle "${SHUFFLE:-0}" --reorder "${REORDER:-0}") |
      awk -v r="$r" -v n="$n" '$1 == n && NF >= 7 {print "liqdem", r, n, $2, $3}' >> "$records"
    for code in lammps liggghts; do
      for p in 1 2; do
        NSTEPS=$steps RANKS=$p PEERS=$code "$repo/bench/peers/run_peers.sh" "$n" 2> /dev/null |
          sed -nE "s/^peer=$code N=$n threads=$p psps=(.*)/$code $r $n $p \\1/p" >> "$records" || true
      done
    done
  done
done

python3 - "$records" "${sizes[@]}" <<'PY'
import statistics, sys
from collections import defaultdict
rows = [l.split() for l in open(sys.argv[1])]
sizes = [int(s) for s in sys.argv[2:]]
psps = defaultdict(dict)   # (code, n, p) -> {round: psps}
loads = defaultdict(list)
for row in rows:
    if row[0] == "load":
        loads[int(row[2])].append(float(row[3]))
    else:
        code, r, n, p, v = row
        psps[(code, int(n), int(p))][int(r)] = float(v)
def med(code, n, p):
    v = list(psps[(code, n, p)].values())
    return statistics.median(v) if v else float("nan")
def ratio(a, b):
    rs = [a[r] / b[r] for r in a if r in b]
    return (statistics.median(rs), len(rs)) if rs else (float("nan"), 0)
print("particle-steps per second, median of the rounds (OMP_WAIT_POLICY=passive)")
print(f"{'N':>7} {'load':>9} {'liqdem 1':>9} {'liqdem 2':>9} {'2/1':>5} {'LAMMPS 1':>9} {'LAMMPS 2':>9} "
      f"{'LIGGGHTS 1':>10} {'LIGGGHTS 2':>10} {'vs LAMMPS 1':>11} {'vs LAMMPS 2':>11}")
for n in sizes:
    l = loads[n] or [float("nan")]
    s21, _ = ratio(psps[("liqdem", n, 2)], psps[("liqdem", n, 1)])
    v1, k1 = ratio(psps[("liqdem", n, 1)], psps[("lammps", n, 1)])
    v2, k2 = ratio(psps[("liqdem", n, 2)], psps[("lammps", n, 2)])
    print(f"{n:>7} {min(l):4.1f}-{max(l):<4.1f} {med('liqdem', n, 1):9.3g} {med('liqdem', n, 2):9.3g} {s21:5.2f} "
          f"{med('lammps', n, 1):9.3g} {med('lammps', n, 2):9.3g} {med('liggghts', n, 1):10.3g} "
          f"{med('liggghts', n, 2):10.3g} {v1:10.2f}x {v2:10.2f}x")
print("2/1 and vs LAMMPS: median of the per-round ratios (each pair measured minutes apart);"
      " load: the 1-minute load average at the start of each round")
PY
