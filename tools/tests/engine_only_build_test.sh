#!/usr/bin/env bash
# The engine-only build (-DGFDR_ENGINE_ONLY=ON) configures and builds simulate without
# GoogleTest, Google Benchmark, FFTW, GSL, Eigen or OpenMP (CMake is told they are absent), and
# the simulate it builds runs a scene.
# Usage: engine_only_build_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source_dir=$1
work=$2
rm -rf "$work"
absent=()
for package in GTest benchmark GSL Eigen3 PkgConfig OpenMP MPI; do
  absent+=("-DCMAKE_DISABLE_FIND_PACKAGE_${package}=ON")
done
cmake -S "$source_dir" -B "$work/build" -DGFDR_ENGINE_ONLY=ON "${absent[@]}" >"$work.log" 2>&1 ||
  { cat "$work.log"; exit 1; }
cmake --build "$work/build" -j2 --target simulate >>"$work.log" 2>&1 || { tail -30 "$work.log"; exit 1; }
"$work/build/tools/simulate" "$source_dir/reference_engine/scenes/r1_small.toml" \
  --set run.duration=1.0 --out "$work/run" --quiet
[ -f "$work/run/summary.json" ] || { echo "engine-only simulate wrote no summary.json" >&2; exit 1; }
echo "engine-only build: simulate $("$work/build/tools/simulate" --version) ran"
