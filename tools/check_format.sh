#!/usr/bin/env bash
# Every C++ source of the repository is as clang-format (.clang-format) writes it. Run by CTest
# (label unit); to fix: tools/check_format.sh --fix. With FILE arguments, checks those instead.
set -euo pipefail
args=()
for a in "$@"; do [ "$a" = --fix ] && args+=("$a") || args+=("$(realpath "$a")"); done
set -- "${args[@]+"${args[@]}"}"
cd "$(dirname "$0")/.."
# Exit 2 (could not check), not 1 (files differ): a test that expects the check to fail must
# not pass for want of the tool.
if ! command -v clang-format >/dev/null; then
  echo "check_format: clang-format not found (apt-get install clang-format)" >&2
  exit 2
fi
if [ $# -gt 0 ] && [ "$1" != --fix ]; then
  files=("$@")
elif git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else
  mapfile -t files < <(find reference_engine verification benchmarks tools \( -name '*.cpp' -o -name '*.hpp' \) | sort)
fi
if [ "${1:-}" = --fix ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  [ -f "$f" ] || { echo "check_format: $f: no such file" >&2; exit 2; }
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files differ from clang-format: ${bad[*]} (fix: tools/check_format.sh --fix)" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files formatted"
