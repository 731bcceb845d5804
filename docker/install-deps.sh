#!/usr/bin/env bash
# Installs every build, test and analysis dependency of uamc from Debian 12's
# packages. Used by the README's two commands, docker/Dockerfile and .ci/run.
# Idempotent: a second run only checks that everything is present.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev
  libbullet-dev            # ships both single and double precision; we use bullet-float64
  libnlopt-cxx-dev
  libhdf5-dev hdf5-tools
  zlib1g-dev               # trace chunks are deflated by uamc itself (storage/series_writer)
  catch2                   # Catch2 v2 (single header)
  libyaml-cpp-dev          # campaign/scenario files with line:column marks
  libcli11-dev             # command-line parsing
  libbenchmark-dev         # Google Benchmark for the micro-benchmarks
  libboost-dev             # Boost.Math quantiles, Boost.Random Sobol direction numbers
  libomp-dev               # harmless with g++ (libgomp comes with gcc); kept for clang users
  openmpi-bin libopenmpi-dev  # optional MPI build (-DUAMC_WITH_MPI=ON)
  python3-numpy python3-scipy python3-matplotlib python3-h5py python3-pytest
  chromium                 # headless browser test of the HTML reports (tests/analysis)
  clang libclang-rt-14-dev # libFuzzer target of the input readers (.ci/fuzz.sh)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Sanity: the double-precision Bullet build must be visible to pkg-config.
pkg-config --exists bullet-float64 || { echo "install-deps: bullet-float64 not found by pkg-config" >&2; exit 1; }
/usr/bin/python3 -c "import numpy, scipy, matplotlib, h5py, pytest" \
  || { echo "install-deps: Debian's Python analysis packages are not importable by /usr/bin/python3" >&2; exit 1; }
echo "install-deps: all dependencies present"
