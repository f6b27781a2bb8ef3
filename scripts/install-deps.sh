#!/usr/bin/env bash
# Installs the Debian packages liqdem builds, tests and plots with; installs only what is missing,
# so it is cheap to run before every build. Needs root (apt-get).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libhdf5-dev hdf5-tools libsqlite3-dev
  libcpp-httplib-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  python3-jsonschema
)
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
