#!/usr/bin/env bash
# Regenerates docs/reference/<command>.prm (every parameter with default, range and
# documentation) from the ParameterHandler declarations: grainflow <command> --print-parameters.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=${1:-$here/build/grainflow}
mkdir -p "$here/docs/reference"
for cmd in point dem calibrate flow demo map; do
  "$bin" "$cmd" --print-parameters > "$here/docs/reference/$cmd.prm.tmp"
  mv "$here/docs/reference/$cmd.prm.tmp" "$here/docs/reference/$cmd.prm"
done
echo "docs/reference/ regenerated"
