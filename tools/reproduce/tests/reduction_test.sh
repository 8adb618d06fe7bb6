#!/usr/bin/env bash
# The reductions of figures.cpp on kept inputs: golden_data/reproduce_tiny holds a tiny
# campaign's realizations (no branch states, no kept Fig. 11 results, so every figure is reduced
# from them) and the figures reduced from them. `reproduce --report-only` on a copy must give
# the same figures and claims: every number within 1e-9 relative (another compiler's roundoff),
# every verdict and string the same. Power: the same comparison fails when one realization of a
# scene is replaced by another of the same kind (a deliberately wrong input).
# Usage: reduction_test.sh REPRODUCE GOLDEN_DIR
set -euo pipefail
reproduce=$1
golden=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)

reduce() { # reduce FOLDER: a copy of the kept inputs, reduced
  mkdir -p "$1"
  cp -r "$golden/campaign.json" "$golden/scenes" "$1/"
  "$reproduce" --scale tiny --report-only --no-plots --quiet --out "$1" >/dev/null
}

reduce "$work/same"
/usr/bin/python3 "$here/compare_figures.py" "$golden/figures" "$work/same/figures"

# Power: one stationary realization of the r = 1 scene duplicated over another.
mkdir -p "$work/wrong"
cp -r "$golden/campaign.json" "$golden/scenes" "$work/wrong/"
cp "$work/wrong/scenes/r1_g0.01/stationary_1.bin" "$work/wrong/scenes/r1_g0.01/stationary_0.bin"
"$reproduce" --scale tiny --report-only --no-plots --quiet --out "$work/wrong" >/dev/null 2>&1 || true
if /usr/bin/python3 "$here/compare_figures.py" "$golden/figures" "$work/wrong/figures" \
  >"$work/wrong.out" 2>&1; then
  echo "a duplicated realization went unnoticed" >&2
  exit 1
fi
grep -q "fig10.json" "$work/wrong.out" || { echo "did not name Fig. 10:" >&2; cat "$work/wrong.out" >&2; exit 1; }
echo "reproduce reductions: kept figures reproduced; a wrong input fails"
