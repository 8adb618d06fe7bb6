#!/usr/bin/env bash
# run_clang_tidy.py has power: it reports a finding in a source of a group (exit 1, naming the
# file and line), and passes clean sources that clash when included together (two files with
# the same file-local name), which it must split rather than report as errors.
set -euo pipefail
runner="$(cd "$(dirname "$0")/.." && pwd)/run_clang_tidy.py"
repo="$(cd "$(dirname "$0")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tools" "$work/build/release"
cp "$repo/.clang-tidy" "$work/.clang-tidy"

write_sources() { # write_sources RETURN: a.cpp returns RETURN as its pointer; b.cpp clashes
  printf 'namespace {\nint shared = 0;\n} // namespace\n\nint* first() {\n    ++shared;\n    return %s;\n}\n' \
    "$1" >"$work/tools/a.cpp"
  printf 'namespace {\nint shared = 1;\n} // namespace\n\nint second() {\n    return shared;\n}\n' \
    >"$work/tools/b.cpp"
  local entries=""
  for f in a b; do
    entries+="{\"directory\": \"$work\", \"file\": \"$work/tools/$f.cpp\", \"command\": \"c++ -std=c++20 -c $work/tools/$f.cpp -o $f.o\"},"
  done
  printf '[%s]\n' "${entries%,}" >"$work/build/release/compile_commands.json"
}

expect() { # expect CODE: the runner must exit with CODE
  local got=0
  /usr/bin/python3 "$runner" --root "$work" >"$work/out" 2>&1 || got=$?
  if [ "$got" != "$1" ]; then
    echo "run_clang_tidy.py: exit $got, expected $1" >&2
    cat "$work/out" >&2
    exit 1
  fi
}

write_sources nullptr
expect 0
grep -q '2 files in 1 groups, 0 findings' "$work/out" || { cat "$work/out" >&2; exit 1; }
write_sources 0
expect 1
grep -q "tools/a.cpp:7:12: .*modernize-use-nullptr" "$work/out" ||
  { echo "the finding does not name a.cpp:7" >&2; cat "$work/out" >&2; exit 1; }
echo "clang_tidy_test: reports a finding in a group, passes clean sources that clash"
