#!/bin/bash
# Builds grainflow with AddressSanitizer and UndefinedBehaviorSanitizer and runs the test suite
# (and the short fuzz run, a ctest test) in it (docs/reliability.md, "Sanitizers").
#   scripts/sanitize.sh [BUILD_DIR] [ctest arguments...]
#   scripts/sanitize.sh /work/build-asan -L 'app|fuzz'     # only the app tests and the fuzz run
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$src/build-sanitize}"
shift || true
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRAINFLOW_SANITIZE=address,undefined \
      -DGRAINFLOW_TEST_INSTALL=OFF "${launcher[@]}"
# The executable and the test programs (not the benchmarks), at the lowest priority: the
# sanitized build is slow and the machine is shared. SANITIZE_JOBS=1 on a loaded machine.
nice -n 19 cmake --build "$build" -j"${SANITIZE_JOBS:-2}" --target grainflow test_constitutive test_dem \
      test_calibration test_fem test_app
# Leaks of the libraries we link (OpenMPI, TBB) at exit are not ours; every other report fails.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cd "$build"
nice -n 19 ctest -j2 --output-on-failure --timeout 1200 "$@"
