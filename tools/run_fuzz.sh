#!/usr/bin/env bash
# The fuzz job: builds the libFuzzer targets of the scene and checkpoint readers with
# clang (-DGFDR_FUZZ=ON, ASan+UBSan) in build/fuzz and runs the CTest tests fuzz_scene and
# fuzz_checkpoint (label fuzz), each for a bounded time on a copy of reference_engine/fuzz/corpus.
# A crash leaves its input in build/fuzz/reference_engine/fuzz/{scene,checkpoint}/artifacts/.
#
# Usage: tools/run_fuzz.sh [extra ctest arguments]
# Environment: GFDR_FUZZ_BUILD_DIR build folder (default build/fuzz)
#              GFDR_FUZZ_SECONDS   time budget of each fuzzer in seconds (default 30)
# Needs clang++ and its libFuzzer runtime (Debian: clang, libclang-rt-14-dev).
# Prints one summary line; exits with ctest's status.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${GFDR_FUZZ_BUILD_DIR:-build/fuzz}
seconds=${GFDR_FUZZ_SECONDS:-30}
# shellcheck source=tools/job_summary.sh
source tools/job_summary.sh run_fuzz

bash tools/install_deps.sh

stage="check for clang++ and libFuzzer"
if ! command -v clang++ >/dev/null; then
  echo "run_fuzz: clang++ not found (apt-get install clang)" >&2
  exit 2
fi
runtime=$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a)
if [ ! -f "$runtime" ]; then
  echo "run_fuzz: clang's libFuzzer runtime is missing (apt-get install libclang-rt-14-dev)" >&2
  exit 2
fi

# RelWithDebInfo: optimised enough to fuzz fast, with line numbers in the crash reports.
stage="configure (${build_dir}, clang++, GFDR_FUZZ=ON)"
CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGFDR_FUZZ=ON -DGFDR_FUZZ_SECONDS="$seconds" >/dev/null
stage="build of scene_fuzz checkpoint_fuzz"
cmake --build "$build_dir" -j2 --target scene_fuzz checkpoint_fuzz
built=$((SECONDS - start))

stage="ctest -L fuzz"
status=0
ctest --test-dir "$build_dir" -L fuzz -j2 --output-on-failure "$@" >"$log" 2>&1 || status=$?
# Without libFuzzer's many progress lines (a crash report, its input and ctest's lines stay).
grep -vE '^(#[0-9]+|INFO:|	NEW_FUNC)' "$log" || true
tests_line=$(grep -E 'tests passed|No tests were found' "$log" | tail -1 || true)
result="${tests_line:-no ctest summary} (libFuzzer ${seconds} s per target, built in ${built} s)"
exit "$status"
