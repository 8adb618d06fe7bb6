#!/usr/bin/env bash
# The README's test command: installs what is missing, configures, builds, runs the default tests
# (everything but the on-demand labels soak, long and calibration), then CI's sanitizer job (the unit tests
# under ASan+UBSan) and the bounded fuzz job. GFDR_QUICK=1 runs the release tests only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release "$@"
if [ "${GFDR_QUICK:-0}" != 1 ]; then
  bash tools/run_sanitizers.sh
  GFDR_FUZZ_SECONDS=${GFDR_FUZZ_SECONDS:-20} bash tools/run_fuzz.sh
fi
