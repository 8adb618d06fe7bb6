#!/usr/bin/env bash
# Every program's --version prints, alone on stdout with exit 0, the version its outputs carry
# (here: the "version" of a simulate run's summary.json).
# Usage: version_flag_test.sh SCENE SIMULATE OTHER_PROGRAM...
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$1
shift
"$1" "$scene" --set run.duration=1.0 --out "$work/run" --quiet
expected=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['version'])" "$work/run/summary.json")
for program in "$@"; do
  printed=$("$program" --version)
  [ "$printed" = "$expected" ] || { echo "$program --version: '$printed', outputs carry '$expected'" >&2; exit 1; }
done
echo "--version of $# programs: $expected"
