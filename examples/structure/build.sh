#!/bin/sh
# Builds the reversal comparison against the libraries of a grainflow build directory
# (default build-str): examples/structure/build.sh [BUILD_DIR]
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build-str}
c++ -std=c++17 -O2 -Wall -I"$root" -I/usr/include/eigen3 "$here/reversal_comparison.cc" \
  -L"$build/lib" -Wl,-rpath,"$build/lib" \
  -lgrainflow_calibration -lgrainflow_dem -lgrainflow_constitutive -lgrainflow_parameters_file -lgrainflow_common \
  -o "$build/reversal_comparison"
echo "$build/reversal_comparison"
