#!/bin/bash
# kill -9 at random moments, then the same command again: the outputs must equal those of an
# uninterrupted run byte for byte (docs/reliability.md, "Kill and rerun").
#
# For each command (dem with checkpoints and --resume, calibrate with a small embedded DEM
# sweep, flow) on the scenes of tests/faults/: run once uninterrupted into OUT and keep it as
# A; then run the same command into a fresh OUT, kill it with SIGKILL at KILLS random moments
# (uniform over the uninterrupted run's wall time), rerun it until it completes, keep that as
# B; compare every file of A and B with cmp. Both runs write into the same folder name, so a
# path printed into an output is the same in both.
#
#   scripts/kill_rerun.sh [GRAINFLOW_BINARY] [KILLS] [SEED] [COMMANDS]
#   scripts/kill_rerun.sh build/grainflow 3 1 "dem calibrate flow"     # the full check
#   scripts/kill_rerun.sh build/grainflow 1 1                          # ctest kill_rerun_short
# Environment: KILL_RERUN_WORKDIR (default: a temporary folder, removed on success);
# KILL_RERUN_SHORT=1 halves the runs (DEM and sweep to t = 3, flow to t = 1.5; ctest).
# Exit status 0 when every file agrees, 1 otherwise (the differing files are listed).
# Not compared: performance.json (dem, each sweep run, flow), the wall-clock time and the steps
# of the last invocation, kept out of every other output for this reason.
set -uo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
binary="$(realpath "${1:-$src/build/grainflow}")"
kills="${2:-3}"
RANDOM="${3:-1}"
commands="${4:-dem calibrate flow}"
scenes="$src/tests/faults"
work="${KILL_RERUN_WORKDIR:-$(mktemp -d /tmp/grainflow_kill_rerun.XXXXXX)}"
mkdir -p "$work"
# One thread per run: the DEM repeats bit for bit at a given thread count (docs/dem.md).
export OMP_NUM_THREADS=1

# The command line of each check in the array cmd (the output folder is appended).
set_command() {
  local short=$([[ "${KILL_RERUN_SHORT:-0}" == 1 ]] && echo 1)
  case "$1" in
    dem) cmd=("$binary" dem "$scenes/dem.prm" --no-progress --resume)
         [[ -n "$short" ]] && cmd+=(-s "Shear/Switch time=2" -s "Shear/End time=3") ;;
    calibrate) cmd=("$binary" calibrate "$scenes/calibrate.prm" --quiet)
         [[ -n "$short" ]] && cmd+=(-s "Sweep/Switch time=2" -s "Sweep/End time=3") ;;
    flow) cmd=("$binary" flow "$scenes/flow.prm" --quiet)
         [[ -n "$short" ]] && cmd+=(-s "Boundary/End time=1.5" -s "Output/Profiles at=1, 1.5") ;;
  esac
  return 0
}

# Runs the command into $1; returns its exit status. Its output goes to $2.
run_once() {
  "${cmd[@]}" -o "$1" >> "$2" 2>&1
}

# Starts the command, kills it with SIGKILL after $1 seconds (if still running).
run_and_kill() {
  local delay="$1" out="$2" log="$3"
  "${cmd[@]}" -o "$out" >> "$log" 2>&1 &
  local pid=$!
  sleep "$delay"
  if kill -0 "$pid" 2> /dev/null; then
    kill -KILL "$pid"
    wait "$pid" 2> /dev/null
    echo "    killed after ${delay} s" | tee -a "$log"
  else
    wait "$pid" 2> /dev/null
    echo "    finished before the kill at ${delay} s" | tee -a "$log"
  fi
}

status=0
for c in $commands; do
  set_command "$c"
  dir="$work/$c"
  rm -rf "$dir"
  mkdir -p "$dir"
  log="$dir/log.txt"
  echo "$c: ${cmd[*]} -o OUT"
  t0=$(date +%s.%N)
  if ! run_once "$dir/out" "$log"; then
    echo "  the uninterrupted run failed (see $log)"
    status=1
    continue
  fi
  seconds=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
  mv "$dir/out" "$dir/A"
  echo "  uninterrupted: $seconds s"
  for ((k = 1; k <= kills; ++k)); do
    # A moment uniform over the uninterrupted run's wall time (1e-4 resolution).
    delay=$(awk -v s="$seconds" -v r=$((RANDOM % 10000)) 'BEGIN { printf "%.2f", s * r / 10000 }')
    run_and_kill "$delay" "$dir/out" "$log"
  done
  attempts=0
  until run_once "$dir/out" "$log"; do
    attempts=$((attempts + 1))
    if ((attempts >= 3)); then
      echo "  the rerun failed $attempts times (see $log)"
      status=1
      continue 2
    fi
  done
  mv "$dir/out" "$dir/B"
  differ=()
  while IFS= read -r f; do
    [[ "$(basename "$f")" == performance.json ]] && continue
    if [[ ! -f "$dir/A/$f" || ! -f "$dir/B/$f" ]] || ! cmp -s "$dir/A/$f" "$dir/B/$f"; then differ+=("$f"); fi
  done < <( (cd "$dir/A" && find . -type f; cd "$dir/B" && find . -type f) | sort -u)
  files=$(cd "$dir/A" && find . -type f ! -name performance.json | wc -l)
  if ((${#differ[@]})); then
    echo "  DIFFERENT: ${#differ[@]} of $files files:"
    for f in "${differ[@]}"; do
      if [[ -f "$dir/A/$f" && -f "$dir/B/$f" ]]; then
        echo "    $f: $(cmp "$dir/A/$f" "$dir/B/$f" 2>&1 | head -1)"
      else
        echo "    $f: only in $([[ -f "$dir/A/$f" ]] && echo A || echo B)"
      fi
    done
    status=1
  else
    echo "  identical: $files files"
  fi
done
if ((status == 0)) && [[ -z "${KILL_RERUN_WORKDIR:-}" ]]; then rm -rf "$work"; else echo "kept: $work"; fi
exit $status
