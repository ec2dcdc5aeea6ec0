#!/bin/bash
# The long scene-fuzzing run (docs/reliability.md, "Fuzzing"): >= 1000 mangled scenes over
# point, dem, flow and calibrate, two at a time, niced. Prints the counts per outcome.
#   scripts/fuzz_long.sh [GRAINFLOW_BINARY] [COUNT] [SEED] [fuzz.py options...]
#   scripts/fuzz_long.sh build/grainflow 1040 17 --verbose --workdir /tmp/fz   # a line per case
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
binary="${1:-$src/build/grainflow}"
count="${2:-1000}"
seed="${3:-17}"
shift $(( $# < 3 ? $# : 3 ))
exec nice python3 "$src/tests/fuzz/fuzz.py" --binary "$binary" --count "$count" --seed "$seed" --timeout 30 --jobs 2 "$@"
