#!/usr/bin/env python3
"""clang-tidy over every C++ source of the project, with the checked-in .clang-tidy.

Every finding is an error. The compile commands of a CMake build are read and the sources are
grouped by their compile flags: each group is checked as one translation unit that includes its sources, so
the standard library's AST is built and matched once per group instead of once per file (clang-tidy
14 runs its matchers over system headers too; a file alone costs about 10 s, mostly there). A group
that does not compile as one unit (file-local names that clash) is split in halves until it does.

Usage: tools/run_clang_tidy.py [--build DIR] [--jobs N] [--list] [FILE.cpp ...]
  FILE.cpp ...   check these sources only (default: every source in compile_commands.json)
  --build DIR    folder with compile_commands.json (default build/release; configured if absent)
  --jobs N       groups checked at a time (default 2)
  --list         print the groups and exit
Prints the findings and one summary line; exit 0 if clean, 1 on any finding, 2 on bad use.
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = REPO  # the sources' tree (--root: another, for the runner's own test)
# Diagnostics in the project's own files (sources included by a group count as headers).
SOURCE_FOLDERS = "(reference_engine|tools|verification|benchmarks)/"
# Off inside a group, which includes .cpp files on purpose and sees each file's declarations
# beside the others' (a declaration of another file's function would count as redundant).
GROUP_ONLY_CHECKS = "-bugprone-suspicious-include,-readability-redundant-declaration"
FINDING = re.compile(r"^(/[^:]+):(\d+):(\d+): (warning|error): (.*) \[([a-z0-9.,-]+)\]$")
GROUP_SIZE = 12
TIMINGS = False


def posix_escape(text):
    """`text` as a POSIX extended regular expression (clang-tidy's), matching itself."""
    return "".join("\\" + c if c in ".^$|()[]{}*+?\\" else c for c in text)


def compile_flags(entry):
    """The command's flags without the compiler, -o OUT, -c SRC: the group key."""
    args = entry["arguments"] if "arguments" in entry else shlex.split(entry["command"])
    flags, skip = [], False
    for arg in args[1:]:
        if skip:
            skip = False
        elif arg in ("-o", "-c"):
            skip = True
        elif not arg.endswith((".cpp", ".cc")):
            flags.append(arg)
    return tuple(flags)


def defines_main(path):
    with open(path, encoding="utf-8") as source:
        return re.search(r"^(int main\(|BENCHMARK_MAIN\(\))", source.read(), re.M) is not None


def load_groups(build, only):
    entries = json.load(open(os.path.join(build, "compile_commands.json")))
    seen, groups = set(), {}
    for entry in entries:
        path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
        if not path.startswith(ROOT + "/") or path.startswith(os.path.realpath(build) + "/"):
            continue  # generated sources are not ours to lint
        if only and path not in only:
            continue
        if path in seen:
            continue  # a source compiled into two targets is checked once
        seen.add(path)
        groups.setdefault(compile_flags(entry), []).append(path)
    chunks = []
    for flags, files in sorted(groups.items(), key=lambda item: sorted(item[1])):
        files.sort()
        programs = [f for f in files if defines_main(f)]  # each program's main goes alone
        libraries = [f for f in files if f not in programs]
        for part in [[f] for f in programs] + [libraries[i:i + GROUP_SIZE]
                                               for i in range(0, len(libraries), GROUP_SIZE)]:
            name = os.path.relpath(os.path.dirname(part[0]), ROOT).replace("/", "_")
            chunks.append((name, flags, part))
    return chunks


def write_group(unity_dir, target, files):
    """One source that includes the group's sources; a lone source is checked as itself."""
    if len(files) == 1:
        return files[0]
    digest = hashlib.sha1("\n".join(files).encode()).hexdigest()[:10]
    source = os.path.join(unity_dir, f"{target}_{digest}.cpp")
    with open(source, "w", encoding="utf-8") as out:
        out.writelines(f'#include "{path}"\n' for path in files)
    return source


def compiling_parts(unity_dir, target, flags, files):
    """The group split in halves until each part compiles as one unit (a syntax check is cheap
    beside the checks; a part of one file is kept, and its own errors are findings)."""
    if len(files) == 1:
        return [files]
    source = write_group(unity_dir, target, files)
    check = subprocess.run(["clang++", "-fsyntax-only", *flags, "-Wno-everything", source],
                           capture_output=True, text=True)
    if check.returncode == 0:
        return [files]
    half = len(files) // 2
    return (compiling_parts(unity_dir, target, flags, files[:half]) +
            compiling_parts(unity_dir, target, flags, files[half:]))


def tidy(unity_dir, target, flags, files):
    """Findings of one group: each block is a finding line and the notes that follow it."""
    findings = []
    for part in compiling_parts(unity_dir, target, flags, files):
        source = write_group(unity_dir, target, part)
        checks = [f"--checks={GROUP_ONLY_CHECKS}"] if len(part) > 1 else []
        # The configuration is the .clang-tidy nearest the source (a group's is the project's).
        header_filter = "^" + posix_escape(ROOT) + "/" + (SOURCE_FOLDERS if ROOT == REPO else "")
        command = ["clang-tidy", "--quiet", f"--header-filter={header_filter}", *checks, source,
                   "--", *flags]
        began = time.time()
        result = subprocess.run(command, capture_output=True, text=True)
        if TIMINGS:
            print(f"run_clang_tidy: {len(part)} files of {target}: {time.time() - began:.1f} s",
                  file=sys.stderr)
        lines = (result.stdout + result.stderr).splitlines()
        blocks = []
        for line in lines:
            if FINDING.match(line):
                blocks.append([line])
            elif blocks and not re.match(r"^\d+ warnings? .*generated", line):
                blocks[-1].append(line)
        findings += ["\n".join(block) for block in blocks]
        if result.returncode != 0 and not blocks:
            findings.append(f"{source}: clang-tidy exited {result.returncode}:\n" +
                            "\n".join(lines[-20:]))
    return findings


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("files", nargs="*")
    parser.add_argument("--build", default=os.environ.get("GFDR_TIDY_BUILD_DIR"))
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--timings", action="store_true", help="print each group's time on stderr")
    parser.add_argument("--root", default=REPO, help=argparse.SUPPRESS)
    args = parser.parse_args()
    global TIMINGS, ROOT
    TIMINGS = args.timings
    ROOT = os.path.realpath(args.root)
    only = {os.path.realpath(f) for f in args.files}
    build = os.path.abspath(args.build or os.path.join(ROOT, "build", "release"))
    os.chdir(ROOT)
    if not shutil.which("clang-tidy"):
        print("run_clang_tidy: clang-tidy not found (apt-get install clang-tidy)", file=sys.stderr)
        return 2
    if args.jobs < 1:
        print(f"run_clang_tidy: --jobs = {args.jobs}, must be at least 1", file=sys.stderr)
        return 2
    if not os.path.isfile(os.path.join(build, "compile_commands.json")):
        subprocess.run(["cmake", "--preset", "release", "-B", build], check=True,
                       stdout=subprocess.DEVNULL)
    groups = load_groups(build, only)
    if only and sum(len(files) for _, _, files in groups) != len(only):
        print("run_clang_tidy: some FILE is not in compile_commands.json", file=sys.stderr)
        return 2
    if args.list:
        for target, _, files in groups:
            print(target, " ".join(os.path.relpath(f, ROOT) for f in files))
        return 0
    start = time.time()
    unity_dir = os.path.join(build, "clang_tidy_groups")
    os.makedirs(unity_dir, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda group: tidy(unity_dir, *group), groups))
    # Headers shared by several groups report the same finding more than once.
    findings = sorted({block for result in results for block in result})
    for block in findings:
        print(block)
    files = sum(len(f) for _, _, f in groups)
    print(f"run_clang_tidy: {files} files in {len(groups)} groups, {len(findings)} findings, "
          f"{time.time() - start:.0f} s")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
