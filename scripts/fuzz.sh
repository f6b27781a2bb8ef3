#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang-14, AddressSanitizer and
# UndefinedBehaviorSanitizer in their own build folder, replays the saved crash inputs
# (fuzz/regressions/<target>/), then fuzzes each target for the given time and prints, per
# target, executions, executions per second and coverage (libFuzzer's cov: edges, ft: features).
#   scripts/fuzz.sh [--time SECONDS] [--runs N] [--seed S] [--only TARGET[,TARGET...]] [--nice N] [--build-dir DIR]
# --time is per target (default 60 without --runs); --runs stops a target after N executions, or
# at --time if that is given too and comes first; --seed
# fixes libFuzzer's random seed, so a run from the same corpus mutates the same way (the test
# suite's short run uses it: it checks the targets still run clean, and finds nothing by chance).
# --nice is the niceness of the build and the fuzzing (default 10; a campaign given a core may run
# nearer 0).
# Targets: case, sweep, http, result (the default four) and result_sealed (the result reader with
# libhdf5's checksum comparisons made to pass, as for a crafted file: docs/fuzzing.md; run only
# when named, since the libhdf5 defects it reaches are open).
# The corpus grows in DIR/corpus/<target> across runs; seeds come from examples/ and tests/.
# A crash leaves its input in DIR/crashes/<target>/ and makes the script exit 1. Exits 77 (a
# skip, for ctest) when clang-14 is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=""
runs=""
seed=""
only=""
niceness=10
build=build-fuzz
while (($#)); do
  case $1 in
    --time) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --nice) niceness=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    *) echo "fuzz: unknown option '$1' (known: --time, --runs, --seed, --only, --nice, --build-dir)" >&2; exit 2 ;;
  esac
done
if ! command -v clang++-14 >/dev/null || ! command -v clang-14 >/dev/null; then
  echo "fuzz: SKIPPED: clang-14/clang++-14 not installed (scripts/install-deps.sh installs them)"
  exit 77
fi
targets=(case sweep http result)
[[ -n $only ]] && IFS=, read -ra targets <<<"$only"  # e.g. --only case,http

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
mkdir -p "$build"
# -O1 with line tables only: quick to build, still fast to run, stack traces with lines;
# assertions stay on.
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DLIQDEM_FUZZ=ON "${launcher[@]}" \
  >"$build/configure.log" \
  || { cat "$build/configure.log"; exit 1; }
# Only the targets asked for (the HTTP one alone needs the whole service built).
binaries=()
for target in "${targets[@]}"; do
  binaries+=("liqdem_fuzz_$target")
  [[ $target == result* ]] && binaries+=(liqdem_fuzz_result_seed)
done
nice -n "$niceness" cmake --build "$build" -j2 --target "${binaries[@]}" >"$build/build.log" 2>&1 \
  || { grep -m5 -A5 "error" "$build/build.log" || tail -50 "$build/build.log"; exit 1; }

# Seeds, rewritten each run from the sources.
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds/case" "$seeds/sweep" "$seeds/http" "$seeds/result"
cp examples/*.json tests/*/data/*.json "$seeds/case/"
# Sweeps: the shipped one, and the shapes tests/sweep/sweep_document_test.cpp builds on
# tests/scene/data/torsion_stress_small.json (product, zip, a top-level start_from, a base by name).
cp examples/resistance_curve.json "$seeds/sweep/"
python3 - "$seeds/sweep" <<'PY'
import json, sys
base = json.load(open("tests/scene/data/torsion_stress_small.json"))
csr = {"name": "csr", "pointer": "/stages/1/control/cyclic_stress_ratio", "values": [0.15, 0.2, 0.3]}
seed = {"pointer": "/scene/particles/seed", "values": [1, 2]}
packed = dict(base, stages=base["stages"][1:], scene=dict(base["scene"], particles={"density": 2650}))
shapes = {
    "product": {"name": "curve", "base": base, "axes": [csr, seed]},
    "zip": {"base": base, "combine": "zip", "axes": [csr, dict(seed, values=[1, 2, 3])]},
    "friction": {"base": base, "axes": [csr, {"pointer": "/stages/0/friction", "values": [0.3, 0.6]}]},
    "start-from": {"base": packed, "start_from": {"job": "7"},
                   "axes": [{"pointer": "/stages/0/control/cyclic_stress_ratio", "values": [0.2, 0.3]}]},
    "base-by-name": {"base": "torsion_stress_small.json", "axes": [csr]},
}
for name, sweep in shapes.items():
    json.dump(sweep, open(f"{sys.argv[1]}/{name}.json", "w"))
PY
http_seed() {  # name method path [body]
  local body=${4-}
  if [[ -n $body ]]; then
    printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1:7431\r\nContent-Type: application/json\r\nIdempotency-Key: k1\r\nContent-Length: %d\r\n\r\n%s' \
      "$2" "$3" "${#body}" "$body" >"$seeds/http/$1"
  else
    printf '%s %s HTTP/1.1\r\nHost: 127.0.0.1:7431\r\nOrigin: http://127.0.0.1:7431\r\n\r\n' "$2" "$3" >"$seeds/http/$1"
  fi
}
for file in tests/service/data/*.json examples/torsion_quick.json examples/boiling.json; do
  http_seed "submit-$(basename "$file" .json)" POST /v1/jobs "$(tr -d '\n' <"$file")"
done
http_seed chain POST /v1/jobs '{"start_from":{"job":"1"},"stages":[]}'
http_seed list GET '/v1/jobs?state=queued&limit=5&offset=0'
http_seed status GET /v1/jobs/1
http_seed result GET /v1/jobs/1/result
http_seed series GET '/v1/jobs/1/series?name=pack/bed_height'
http_seed cancel POST /v1/jobs/1/cancel
http_seed health GET /v1/health
http_seed openapi GET /v1/openapi.json
[[ -x $build/fuzz/liqdem_fuzz_result_seed ]] && "$build/fuzz/liqdem_fuzz_result_seed" "$seeds/result/seed.h5"

# Leaks inside libhdf5 on damaged files are the library's (fuzz/lsan.supp says which).
export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0
# A malloc() of a size no allocator can give (over AddressSanitizer's 1 TiB) returns NULL, as
# glibc's does, instead of aborting: C code (libhdf5, SQLite) checks it and fails the call. C++
# new still aborts, and any single allocation over -rss_limit_mb (2 GB) that does succeed is still
# a crash (libFuzzer's malloc limit), as is a resident size over it (docs/fuzzing.md).
export ASAN_OPTIONS=allocator_may_return_null=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}
status=0
summary=()
for target in "${targets[@]}"; do
  binary=$build/fuzz/liqdem_fuzz_$target
  corpus=$build/corpus/$target
  crashes=$build/crashes/$target
  mkdir -p "$corpus" "$crashes"
  regressions=(fuzz/regressions/"$target"/*)
  if [[ -e ${regressions[0]} ]]; then
    echo "fuzz: $target: replaying ${#regressions[@]} saved crash inputs"
    "$binary" "${regressions[@]}" >"$build/$target-regressions.log" 2>&1 \
      || { tail -40 "$build/$target-regressions.log"; status=1; continue; }
  fi
  limit=()
  [[ -n $runs ]] && limit+=(-runs="$runs")
  [[ -n $seconds || -z $runs ]] && limit+=(-max_total_time="${seconds:-60}")
  [[ -n $seed ]] && limit+=(-seed="$seed")
  echo "fuzz: $target: ${limit[*]}"
  log=$build/$target.log
  # -timeout is wall-clock: on the shared machine, under nice, 10 s fired on inputs that run in
  # 20-50 ms when the process was not scheduled; 60 s still catches a hang (a loop in libhdf5).
  # -reload=0: libFuzzer rereads the corpus folder every second by default, to pick up what
  # parallel jobs add, and re-executes the files it finds newer than its last read (at first,
  # the whole corpus); one process fuzzes a folder here (docs/fuzzing.md, measured).
  if ! nice -n "$niceness" "$binary" "${limit[@]}" -print_final_stats=1 -timeout=60 -rss_limit_mb=2048 -reload=0 \
      -artifact_prefix="$crashes/" "$corpus" "$seeds/${target%_sealed}" >"$log" 2>&1; then
    echo "fuzz: $target: FAILED, input saved in $crashes/:"
    grep -m1 -A30 -E "ERROR: |runtime error|deadly signal" "$log" || tail -30 "$log"
    status=1
  fi
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  per_second=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
  coverage=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1)
  summary+=("$(printf '%-7s %12s execs %8s exec/s  %s' "$target" "${executed:-?}" "${per_second:-?}" "${coverage:-?}")")
done
echo "fuzz: summary (target, executions, executions per second, edges covered, features, corpus)"
printf '  %s\n' "${summary[@]}"
exit $status
