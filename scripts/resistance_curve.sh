#!/bin/bash
# The shipped resistance curve (examples/resistance_curve.json) through liqdemd, in one command:
#   scripts/resistance_curve.sh --executor workers|slurm [--out DIR] [--build DIR] [--port N]
#                               [--sweep FILE] [--compare TABLE.csv]
# starts a loopback liqdemd on a fresh data folder in DIR (for slurm: first a private one-node
# Slurm in DIR/slurm, the tests' tests/slurm/one_node_slurm.sh), submits the sweep with
# `liqdem sweep submit --wait`, fetches the table and the results into DIR, draws
# DIR/resistance_curve.png and stops everything it started, on any exit. One job at a time, one
# thread per run (the settings docs/sweeps.md's tables were measured with). --compare: then
# compares the table child by child with another run's table.csv (every column but job and
# wall_seconds) and exits 1 if any differs. docs/sweeps.md.
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
executor="" out="" build=$source_dir/build port=0 sweep=$source_dir/examples/resistance_curve.json compare=""
usage() { echo "usage: $0 --executor workers|slurm [--out DIR] [--build DIR] [--port N] [--sweep FILE] [--compare TABLE.csv]" >&2; exit 2; }
while (($#)); do
  [[ $# -ge 2 ]] || usage
  case $1 in
    --executor) executor=$2 ;;
    --out) out=$2 ;;
    --build) build=$2 ;;
    --port) port=$2 ;;
    --sweep) sweep=$2 ;;
    --compare) compare=$(realpath "$2") ;;
    *) usage ;;
  esac
  shift 2
done
[[ $executor == workers || $executor == slurm ]] || usage
out=${out:-resistance_curve-$executor}
liqdemd=$(realpath "$build/server/liqdemd") liqdem=$(realpath "$build/cli/liqdem")
[[ -x $liqdemd && -x $liqdem ]] || { echo "no liqdemd and liqdem under $build (build first)" >&2; exit 2; }
[[ ! -e $out/data ]] || { echo "$out/data exists: give a new --out (the run starts from a fresh data folder)" >&2; exit 2; }
mkdir -p "$out"
out=$(realpath "$out")

daemon=""
cleanup() {
  local status=$?
  if [[ -n $daemon ]]; then kill -TERM "$daemon" 2>/dev/null || true; wait "$daemon" 2>/dev/null || true; fi
  if [[ $executor == slurm ]]; then slurm_drain; slurm_stop; fi
  exit $status
}
trap cleanup EXIT
trap 'exit 130' INT TERM

flags=(--workers 1)
if [[ $executor == slurm ]]; then
  source "$source_dir/tests/slurm/one_node_slurm.sh"
  slurm_start "$out/slurm"
  flags+=(--executor slurm --slurm-liqdem "$liqdem" --slurm-cpus-per-job 1)
else
  flags+=(--executor workers --threads-per-job 1)
fi

started=$(date +%s)
"$liqdemd" --listen 127.0.0.1 --port "$port" --data "$out/data" "${flags[@]}" \
  > "$out/liqdemd.stdout" 2> "$out/liqdemd.log" &
daemon=$!
server=""
for ((i = 0; i < 100; i++)); do
  server=$(sed -n 's/^liqdemd listening on //p' "$out/liqdemd.stdout")
  [[ -n $server ]] && break
  kill -0 "$daemon" 2>/dev/null || break
  sleep 0.1
done
[[ -n $server ]] || { echo "liqdemd did not start; its log:" >&2; tail -20 "$out/liqdemd.log" >&2; exit 1; }
echo "liqdemd ($executor) at $server, data in $out/data"

# The progress lines go to the terminal and to progress.log; the table to table.txt.
set +e
"$liqdem" --server "$server" sweep submit "$sweep" --wait --interval 10 2>&1 > "$out/table.txt" |
  tee "$out/progress.log"
submitted=${PIPESTATUS[0]}
set -e
sweep_id=$(sed -n 's/^submitted sweep \([0-9]*\)$/\1/p' "$out/progress.log")
[[ -n $sweep_id ]] || exit 1
"$liqdem" --server "$server" sweep fetch "$sweep_id" -o "$out"
"$liqdem" sweep plot "$out/table.json" -o "$out/resistance_curve.png"
cat "$out/table.txt"
echo "sweep $sweep_id through liqdemd --executor $executor: $(($(date +%s) - started)) s from liqdemd's start to the table"
((submitted == 0)) || exit "$submitted"
[[ -z $compare ]] && exit 0
python3 - "$compare" "$out/table.csv" <<'PY'
import csv, sys
read = lambda f: {row["child"]: row for row in csv.DictReader(open(f))}
reference, measured = read(sys.argv[1]), read(sys.argv[2])
differences = [f"child {child} {column}: {measured.get(child, {}).get(column)} here, {row[column]} in the reference"
               for child, row in reference.items() for column in row if column not in ("job", "wall_seconds")
               if measured.get(child, {}).get(column) != row[column]]
print("\n".join(differences) if differences else f"every child equals {sys.argv[1]} (all columns but job and wall_seconds)")
sys.exit(1 if differences else 0)
PY
