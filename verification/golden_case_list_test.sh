#!/usr/bin/env bash
# Every verify case has a golden folder with a compare.toml (so CMake registers its golden
# test), and every such folder is a case.
# Usage: golden_case_list_test.sh VERIFY GOLDEN_DATA
set -euo pipefail
cases=$("$1" --list | cut -d' ' -f1 | sort)
folders=$(cd "$2" && for f in */compare.toml; do dirname "$f"; done | sort)
if [ "$cases" != "$folders" ]; then
  echo "verify --list and golden_data/*/compare.toml differ:" >&2
  diff <(echo "$cases") <(echo "$folders") >&2 || true
  exit 1
fi
echo "golden cases: $(echo $cases)"
