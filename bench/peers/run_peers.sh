#!/usr/bin/env bash
# Runs the peer codes' packing benchmark (LIGGGHTS deposits and times the settled bed, LAMMPS
# times the same bed) for the given particle counts and prints, per timed run,
#   peer=<code> N=<n> threads=<p> psps=<particle-steps per second>
# where p is the number of MPI ranks (the peers parallelise with MPI, one rank per core).
#
#   bench/peers/run_peers.sh N [N ...]
# env: PEERS_DIR      the reference cases (default: ../shared/peers beside the repository);
#                     read-only, copied into PEERS_SCRATCH before anything runs
#      PEERS_SCRATCH  work folder (default: build/peers in the repository). Settled beds in
#                     <scratch>/liggghts-packing/out are reused by later calls: deposition is
#                     the slow part (about 45 s for N = 5000 and 8 min for 50,000 on 2 cores)
#      PEERS          codes to run, default "liggghts lammps" (lammps needs liggghts' bed)
#      NSTEPS         timed steps on the settled bed, default 20000
#      RANKS          rank counts to time, default "1 2"
# Install the peers with: scripts/install-deps.sh --peers
set -euo pipefail

repo=$(cd "$(dirname "$0")/../.." && pwd)
peers_dir=${PEERS_DIR:-$repo/../shared/peers}
scratch=${PEERS_SCRATCH:-$repo/build/peers}
codes=${PEERS:-liggghts lammps}
export NSTEPS=${NSTEPS:-20000} RANKS=${RANKS:-1 2}

if (($# == 0)); then
  echo "usage: $0 N [N ...]   (particle counts, e.g. 5000 20000 50000)" >&2
  exit 2
fi
for n in "$@"; do
  [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "run_peers: N must be a positive integer, got '$n'" >&2; exit 2; }
done
for code in $codes; do
  [[ $code == liggghts || $code == lammps ]] ||
    { echo "run_peers: unknown peer '$code' in PEERS (liggghts, lammps)" >&2; exit 2; }
done
[[ -d $peers_dir/liggghts-packing && -d $peers_dir/lammps-packing ]] ||
  { echo "run_peers: no peer cases in '$peers_dir' (set PEERS_DIR)" >&2; exit 2; }

missing=()
for tool in mpirun /usr/bin/time /usr/bin/python3; do command -v "$tool" > /dev/null || missing+=("$tool"); done
for code in $codes; do
  binary=$([[ $code == lammps ]] && echo lmp || echo liggghts)
  command -v "$binary" > /dev/null || missing+=("$binary")
done
/usr/bin/python3 -c 'import numpy, scipy' 2> /dev/null || missing+=("python3-numpy/python3-scipy")
if ((${#missing[@]})); then
  echo "run_peers: missing ${missing[*]}; install with scripts/install-deps.sh --peers" >&2
  exit 2
fi

# The inputs are refreshed on every call; out/ (settled beds, logs) is kept.
mkdir -p "$scratch"
for case_dir in common liggghts-packing lammps-packing; do
  mkdir -p "$scratch/$case_dir"
  cp -f "$peers_dir/$case_dir"/* "$scratch/$case_dir/"
  chmod -R u+w "$scratch/$case_dir"
done

status=0
for code in $codes; do
  log="$scratch/$code-packing/run_peers.log"
  if [[ $code == lammps ]]; then
    for n in "$@"; do
      [[ -f $scratch/liggghts-packing/out/dep$n.dump ]] && continue
      echo "run_peers: lammps times the bed LIGGGHTS settled; there is none for N=$n yet" \
           "(run with liggghts in PEERS first)" >&2
      status=1
      continue 2
    done
  fi
  echo "run_peers: $code N=$* NSTEPS=$NSTEPS RANKS='$RANKS' (log: $log)" >&2
  if ! "$scratch/$code-packing/run.sh" "$@" > "$log" 2>&1; then
    echo "run_peers: $code failed; the end of its log:" >&2
    tail -n 20 "$log" >&2
    status=1
    continue
  fi
  # FIGURES <code> N=<n> ranks=<p> steps=<s> loop_s=<t> ... psps=<v> ...
  for n in "$@"; do
    for p in $RANKS; do
      line=$(grep -E "^FIGURES $code N=$n ranks=$p " "$log" | tail -n 1 || true)
      if [[ -z $line ]]; then
        echo "run_peers: $code printed no figures for N=$n ranks=$p; the end of its log:" >&2
        tail -n 5 "$log" >&2
        status=1
        continue
      fi
      psps=$(sed -E 's/.* psps=([^ ]+).*/\1/' <<< "$line")
      echo "peer=$code N=$n threads=$p psps=$psps"
    done
  done
done
exit $status
