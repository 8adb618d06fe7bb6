#!/usr/bin/env bash
# clang-tidy over the engine, reference_engine/*.cpp and the engine headers they
# include, with the checked-in .clang-tidy (every finding is an error), using the compile
# commands of the release build (configured first if it has not been yet; nothing is built).
#
# Usage: tools/run_clang_tidy.sh [FILE.cpp...]   (default: reference_engine/*.cpp)
# Environment: GFDR_TIDY_BUILD_DIR folder holding compile_commands.json (default build/release)
# Prints the findings and one summary line; exits 1 if there is any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
build_dir=${GFDR_TIDY_BUILD_DIR:-build/release}

if ! command -v clang-tidy >/dev/null; then
  echo "run_clang_tidy: clang-tidy not found (apt-get install clang-tidy)" >&2
  exit 2
fi
if [ ! -f "$build_dir/compile_commands.json" ]; then
  cmake --preset release -B "$build_dir" >/dev/null
fi

if [ $# -gt 0 ]; then files=("$@"); else files=(reference_engine/*.cpp); fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
# Two files at a time (2 cores); --quiet drops the "N warnings generated" noise of system headers
# from stdout, and the count lines clang-tidy prints on stderr are filtered below.
printf '%s\n' "${files[@]}" |
  xargs -P 2 -I{} clang-tidy -p "$build_dir" --quiet {} >"$log" 2>&1 || status=$?
grep -vE '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^Use -system-headers' \
  "$log" || true
findings=$(grep -cE '(warning|error): .*\[[a-z0-9.,-]+\]$' "$log" || true)
echo "run_clang_tidy: ${#files[@]} files, ${findings} findings, $((SECONDS - start)) s, exit ${status}"
exit "$status"
