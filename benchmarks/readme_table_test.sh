#!/usr/bin/env bash
# The table of benchmarks/README.md is what plot_benchmarks.py writes from results/bench_events.json
# (generated, never copied by hand): rewritten into a copy, the copy equals the README.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$here/README.md" "$work/README.md"
/usr/bin/python3 "$here/plot_benchmarks.py" --events "$here/results/bench_events.json" \
  --floor "$here/results/bench_floor.json" --readme "$work/README.md" --out "$work" >/dev/null
diff "$here/README.md" "$work/README.md" ||
  { echo "benchmarks/README.md: the table differs from results/bench_events.json (regenerate it)" >&2; exit 1; }
echo "benchmarks/README.md: the table is the one results/bench_events.json gives"
