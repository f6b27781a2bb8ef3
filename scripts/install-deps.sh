#!/usr/bin/env bash
# Installs the Debian packages liqdem builds, tests and plots with; installs only what is missing,
# so it is cheap to run before every build. Needs root (apt-get). libjs-* are the web view's
# browser libraries (liqdemd serves them from /usr/share/javascript); chromium, chromium-driver
# and python3-selenium run its browser test (ctest -L browser).
#   --peers  also the peer DEM codes bench/peers/run_peers.sh compares against (not by default:
#            they are large and only the benchmark needs them)
#   --slurm  also slurm-wlm and munge, for the test against a real one-node Slurm
#            (ctest -R slurm_end_to_end, label verification; docs/cluster.md)
set -euo pipefail
with_peers=0
with_slurm=0
for arg in "$@"; do
  case $arg in
    --peers) with_peers=1 ;;
    --slurm) with_slurm=1 ;;
    *) echo "install-deps: unknown option '$arg' (known: --peers, --slurm)" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libsqlite3-dev
  libcpp-httplib-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox libxml2-utils
  python3-jsonschema
  libjs-chart.js libjs-three
  chromium chromium-driver python3-selenium
  clang-14 libclang-rt-14-dev libomp-14-dev
)
if ((with_peers)); then
  packages+=(liggghts lammps openmpi-bin python3-numpy python3-scipy time)
fi
if ((with_slurm)); then
  packages+=(slurm-wlm munge)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#packages[@]} packages present"
fi
