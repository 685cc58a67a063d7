#!/usr/bin/env bash
# Installs the Debian 12 packages sliver needs to build, test, fuzz (clang and its libFuzzer runtime),
# benchmark, and build and test the Python module (Debian's python3). Idempotent; run as root.
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libboost-dev libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev catch2 libginac-dev
  nlohmann-json3-dev libcli11-dev libtbb-dev libmpfr-dev libgmp-dev gnuplot-nox
  libmpfi-dev zlib1g-dev libbenchmark-dev libslicot-dev libdsdp-dev libpagmo-dev
  libopenmpi-dev openmpi-bin
  clang libclang-rt-14-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-mpmath python3-nbconvert python3-ipykernel
  python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
