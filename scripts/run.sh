#!/usr/bin/env bash
# grainflow's one entry point on a fresh Debian 12 machine (as root):
#   bash scripts/run.sh demo [grainflow demo options]   set up, build, run the end-to-end demo
#   bash scripts/run.sh test                            set up, build, run the whole test suite
#   bash scripts/run.sh build                           set up and build only
# Set-up installs only the Debian packages that are missing; a second run costs nothing.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${GRAINFLOW_BUILD_DIR:-$here/build}
mode=${1:-demo}; shift || true

packages=(cmake g++ make libdeal.ii-dev petsc-dev libsundials-dev libeigen3-dev
          libgtest-dev libbenchmark-dev nlohmann-json3-dev gnuplot-nox
          libnlopt-dev libnlopt-cxx-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "grainflow: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then echo "grainflow: need root to install packages" >&2; exit 1; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
# The DEM's OpenMP threads sleep when they wait instead of spinning: libgomp reads this before
# main() runs, and spinning threads starve each other when runs share the cores (ctest -j,
# the calibration's sweep, a busy machine).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$jobs"

case "$mode" in
  build) ;;
  test)
    cd "$build"
    ctest --output-on-failure -j "$jobs" "$@"
    ;;
  demo)
    "$build/grainflow" demo "$@"
    ;;
  *) echo "usage: scripts/run.sh demo|test|build [options]" >&2; exit 2 ;;
esac
