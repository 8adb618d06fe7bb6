#!/usr/bin/env bash
# check_format.sh has power: it fails on a misformatted file (exit 1, naming it) and passes a
# formatted one. Without clang-format it cannot tell, and exits 2: then this test fails too,
# rather than pass on "the check failed" (CI installs clang-format, tools/install_deps.sh).
set -euo pipefail
check="$(cd "$(dirname "$0")/.." && pwd)/check_format.sh"
# In the working directory (CTest: the build tree), so that the repository's .clang-format
# governs the files.
work=$(mktemp -d "$PWD/check_format_test.XXXXXX")
trap 'rm -rf "$work"' EXIT

expect() { # expect CODE FILE: check_format.sh FILE must exit with CODE
  local code=$1 file=$2 got=0
  bash "$check" "$file" >"$work/out" 2>&1 || got=$?
  if [ "$got" != "$code" ]; then
    echo "check_format.sh $(basename "$file"): exit $got, expected $code" >&2
    cat "$work/out" >&2
    exit 1
  fi
}

printf 'int  main( ){return 0;}\n' >"$work/misformatted.cpp"
expect 1 "$work/misformatted.cpp"
grep -q 'misformatted.cpp' "$work/out" || { echo "the failure does not name the file" >&2; exit 1; }
printf 'int main() {\n    return 0;\n}\n' >"$work/formatted.cpp"
expect 0 "$work/formatted.cpp"
echo "check_format_test: fails on a misformatted file, passes a formatted one"
