#!/usr/bin/env bash
# The layer rules (docs/ARCHITECTURE.md) hold for the repository, and the check finds each kind
# of violation in a small fake tree.
# Usage: include_rules_test.sh SOURCE_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
/usr/bin/python3 "$here/include_rules.py" "$1"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work"/{reference_engine,tools/lib/analysis/tests,tools/lib/measure/tests,verification,benchmarks}
touch "$work"/reference_engine/engine.hpp "$work"/tools/lib/analysis/fdr.hpp \
  "$work"/tools/lib/analysis/tests/support.hpp "$work"/tools/lib/measure/ensemble.hpp
printf '#include "engine.hpp"\n' >"$work/reference_engine/engine.cpp"
printf '#include "reference_engine/engine.hpp"\n#include "analysis/fdr.hpp"\n' \
  >"$work/tools/lib/measure/ensemble.cpp"
printf '#include "analysis/tests/support.hpp"\n' >"$work/tools/lib/measure/tests/ok_test.cpp"
/usr/bin/python3 "$here/include_rules.py" "$work" >/dev/null ||
  { echo "a clean fake tree failed" >&2; /usr/bin/python3 "$here/include_rules.py" "$work" >&2; exit 1; }

printf '#include "measure/ensemble.hpp"\n' >"$work/reference_engine/up.cpp"  # engine -> measure
printf '#include "ensemble.hpp"\n' >"$work/benchmarks/bare.cpp"               # bare, elsewhere
printf '#include "analysis/tests/support.hpp"\n' >"$work/benchmarks/support.cpp" # test support
printf '#include "../reference_engine/engine.hpp"\n' >"$work/verification/rel.cpp"
if /usr/bin/python3 "$here/include_rules.py" "$work" >"$work/out"; then
  echo "violations went unnoticed" >&2
  exit 1
fi
for expected in "reference_engine/up.cpp: engine may not include measure" \
  "benchmarks/bare.cpp: \"ensemble.hpp\" is not in its folder" \
  "benchmarks/support.cpp: \"analysis/tests/support.hpp\" is test support" \
  "verification/rel.cpp: \"../reference_engine/engine.hpp\" leaves its layer" \
  "include_rules: 4 violations"; do
  grep -qF "$expected" "$work/out" || { echo "missing: $expected" >&2; cat "$work/out" >&2; exit 1; }
done
echo "include rules: the repository follows them; each kind of violation is found"
