#!/bin/bash
# liqdemd --executor slurm against a real one-node Slurm started here (tests/slurm/README.md):
#   slurm_end_to_end.sh LIQDEMD LIQDEM SOURCE_DIR [DRIVER OPTIONS...]
# starts munged, slurmctld and slurmd in a temporary folder (SLURM_CONF points at the generated
# slurm.conf, munge has its own key and socket; /etc is not touched), runs
# tests/slurm/sweep_through_slurm.py against them and stops every daemon it started on any exit.
set -euo pipefail
liqdemd=$1 liqdem=$2 source_dir=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/one_node_slurm.sh"
root=$(mktemp -d /tmp/liqdem-slurm-test.XXXXXX)
driver=""
cleanup() {
  local status=$?
  if [[ -n $driver ]]; then kill -TERM "$driver" 2>/dev/null || true; wait "$driver" 2>/dev/null || true; fi
  # The driver writes liqdemd's pid here while one runs; a driver killed by ctest leaves it.
  if [[ -s $root/liqdemd.pid ]]; then kill -KILL "$(cat "$root/liqdemd.pid")" 2>/dev/null || true; fi
  slurm_drain
  slurm_stop
  if [[ $status -eq 0 ]]; then rm -rf "$root"; else echo "kept $root (logs in $root/slurm/log, $root/*.log)" >&2; fi
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM
slurm_start "$root/slurm"
# In the background, so a TERM or INT reaches the trap at once, not after the driver ends.
timeout 900 python3 "$here/sweep_through_slurm.py" --liqdemd "$(realpath "$liqdemd")" \
  --liqdem "$(realpath "$liqdem")" --source "$(realpath "$source_dir")" --work "$root" "$@" &
driver=$!
wait "$driver"
