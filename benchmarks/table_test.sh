#!/usr/bin/env bash
# results/TABLE.md is what plot_benchmarks.py writes from results/bench_events.json and
# results/bench_floor.json (generated, never copied by hand): written again into a scratch
# folder, it equals the kept one.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$here/plot_benchmarks.py" --events "$here/results/bench_events.json" \
  --floor "$here/results/bench_floor.json" --table "$work/TABLE.md" --out "$work" >/dev/null
diff "$here/results/TABLE.md" "$work/TABLE.md" ||
  { echo "benchmarks/results/TABLE.md differs from results/bench_events.json (regenerate it)" >&2; exit 1; }
echo "benchmarks/results/TABLE.md is the one results/bench_events.json gives"
