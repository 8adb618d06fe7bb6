#!/usr/bin/python3
"""include_rules.py ROOT: every #include "..." of the C++ sources under ROOT follows the layer
rules of docs/ARCHITECTURE.md. A header of the same folder is included by its bare name; any
other by its prefixed path ("reference_engine/X.hpp", "analysis/X.hpp", "run_io/X.hpp",
"measure/X.hpp", "program/X.hpp", "verification/X.hpp"), and only from a layer allowed to use it. Tests may also
include the test support of the layers they may use ("analysis/tests/X.hpp"). Prints each
violation; exit 1 if any."""
import os
import re
import sys

# Layer of a source file: the first matching folder prefix (paths from ROOT).
LAYERS = [
    ("reference_engine/", "engine"),
    ("tools/lib/analysis/", "analysis"),
    ("tools/lib/run_io/", "run_io"),
    ("tools/lib/measure/", "measure"),
    ("tools/lib/program/", "program"),
    ("tools/analyze/", "analyze"),
    ("tools/reproduce/", "reproduce"),
    ("tools/", "tools"),
    ("verification/", "verification"),
    ("benchmarks/", "benchmarks"),
]
# What each layer may include (besides itself).
ALLOWED = {
    "engine": set(),
    "analysis": set(),
    "run_io": {"engine", "analysis", "measure"},
    "measure": {"engine", "analysis"},
    "program": {"engine"},
    "analyze": {"engine", "analysis", "run_io", "measure", "program"},
    "reproduce": {"engine", "analysis", "measure", "program"},
    "tools": {"engine", "program"},
    "verification": {"engine", "analysis", "measure", "program"},
    "benchmarks": {"engine", "analysis", "measure", "program"},
}
# Prefix of an include -> the layer it names.
PREFIXES = {"reference_engine": "engine", "analysis": "analysis", "run_io": "run_io",
            "measure": "measure", "program": "program", "verification": "verification"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of(path):
    for prefix, layer in LAYERS:
        if path.startswith(prefix):
            return layer
    return None


def violations(root):
    for directory, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if d not in ("build", ".git") and not d.startswith(".")]
        for name in sorted(files):
            if not name.endswith((".cpp", ".hpp")):
                continue
            path = os.path.relpath(os.path.join(directory, name), root)
            layer = layer_of(path)
            if layer is None:
                continue
            is_test = "/tests/" in "/" + path or "/fuzz/" in "/" + path
            with open(os.path.join(directory, name), encoding="utf-8") as handle:
                text = handle.read()
            for include in INCLUDE.findall(text):
                if "/" not in include or include.startswith("../"):
                    target = os.path.normpath(os.path.join(os.path.dirname(path), include))
                    if not os.path.exists(os.path.join(root, target)):
                        yield "%s: \"%s\" is not in its folder (use a prefixed path)" % (
                            path, include)
                    elif layer_of(target) != layer:
                        yield "%s: \"%s\" leaves its layer by a relative path" % (path, include)
                    continue
                prefix = include.split("/")[0]
                used = PREFIXES.get(prefix)
                if used is None:
                    yield "%s: \"%s\" names no layer (prefixes: %s)" % (
                        path, include, ", ".join(sorted(PREFIXES)))
                    continue
                target = ("tools/lib/" + include) if used in ("analysis", "run_io", "measure", "program") \
                    else include
                if not os.path.exists(os.path.join(root, target)):
                    yield "%s: \"%s\" does not exist" % (path, include)
                elif used != layer and used not in ALLOWED[layer]:
                    yield "%s: %s may not include %s (\"%s\")" % (path, layer, used, include)
                elif "/tests/" in include and not is_test:
                    yield "%s: \"%s\" is test support, included outside the tests" % (
                        path, include)


def main(root):
    found = list(violations(root))
    for line in found:
        print(line)
    print("include_rules: %d violations" % len(found))
    return 1 if found else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
