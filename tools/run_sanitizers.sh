#!/usr/bin/env bash
# The sanitizer job: the unit tests (CTest label `unit`) built with the `dev` preset
# (Debug, -fsanitize=address,undefined -fno-sanitize-recover=all) and run under a wall-time
# budget. Only the targets the unit tests need are built: every gfdr_add_gtest(... LABELS unit)
# and every program a unit test runs ($<TARGET_FILE:...>), read from the CMake files, so that a
# new unit test is picked up without editing this script.
#
# Usage: tools/run_sanitizers.sh [extra ctest arguments]
# Environment: GFDR_DEV_BUILD_DIR   build folder (default build/dev, the preset's)
#              GFDR_SANITIZE_BUDGET wall-time budget of the test run in seconds (default 900)
# Prints one summary line; exits with ctest's status (124: the budget ran out).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${GFDR_DEV_BUILD_DIR:-build/dev}
budget=${GFDR_SANITIZE_BUDGET:-900}
# shellcheck source=tools/job_summary.sh
source tools/job_summary.sh run_sanitizers

bash tools/install_deps.sh

stage="target discovery"
# shellcheck disable=SC2016 # the single-quoted text is a Perl program
mapfile -t targets < <(
  grep -rlE --include=CMakeLists.txt --include='*.cmake' 'LABELS +unit' \
      CMakeLists.txt reference_engine tools verification benchmarks |
    xargs perl -0777 -ne '
      while (/gfdr_add_gtest\(\s*([\w-]+)([^)]*)\)/g) {
        my ($name, $body) = ($1, $2);
        print "$name\n" if $body =~ /LABELS\s[^)]*\bunit\b/;
      }
      print "$1\n" while /\$<TARGET_FILE:([\w-]+)>/g;' |
    sort -u)
[ ${#targets[@]} -gt 0 ] || exit 2

stage="configure (cmake --preset dev -B ${build_dir})"
cmake --preset dev -B "$build_dir" >/dev/null
stage="build of ${targets[*]}"
cmake --build "$build_dir" -j2 --target "${targets[@]}"
built=$((SECONDS - start))

# A unit-test executable that is missing would only show up as <target>_NOT_BUILT (no label):
# a failure of this script's target list, not a passing run with fewer tests.
stage="check that every unit-test target was built"
listed=$(ctest --test-dir "$build_dir" -N)
for t in "${targets[@]}"; do
  if grep -q ": ${t}_NOT_BUILT\$" <<<"$listed"; then
    echo "run_sanitizers: unit-test target $t was not built" >&2
    exit 2
  fi
done

# The dev test preset: label unit, 2 jobs, output on failure. ctest --preset always runs in the
# preset's build/dev, so another build folder gets the same settings spelled out.
# No single test may take longer than the whole budget.
stage="ctest (budget ${budget} s)"
if [ "$build_dir" = build/dev ]; then
  ctest_args=(--preset dev)
else
  ctest_args=(--test-dir "$build_dir" -L unit -j 2 --output-on-failure)
fi
status=0
timeout --signal=TERM --kill-after=30 "$budget" \
  ctest "${ctest_args[@]}" --timeout "$budget" "$@" 2>&1 | tee "$log" || status=$?
tests_line=$(grep -E 'tests passed|No tests were found' "$log" | tail -1 || true)
[ "$status" -eq 124 ] && tests_line="budget of ${budget} s exceeded"
result="${tests_line:-no ctest summary} (ASan+UBSan unit tests, ${#targets[@]} targets built in ${built} s)"
exit "$status"
