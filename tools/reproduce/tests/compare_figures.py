#!/usr/bin/python3
"""compare_figures.py GOLDEN NEW: every figN.json and claims.json of the folder GOLDEN against
the same file in NEW, ignoring provenance (version, timings). Numbers must agree within 1e-9
relative (1e-12 absolute), everything else exactly. Names each difference; exit 1 if any."""
import json
import math
import os
import sys

IGNORED = {"provenance"}


def differences(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        keys = (set(a) | set(b)) - IGNORED
        for key in sorted(keys):
            if key not in a or key not in b:
                yield "%s.%s: only in %s" % (path, key, "golden" if key in a else "new")
            else:
                yield from differences(a[key], b[key], path + "." + key)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield "%s: %d entries, golden %d" % (path, len(b), len(a))
        else:
            for i, (x, y) in enumerate(zip(a, b)):
                yield from differences(x, y, "%s[%d]" % (path, i))
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and \
            not isinstance(a, bool) and not isinstance(b, bool):
        if not (a == b or abs(a - b) <= 1e-12 + 1e-9 * abs(a) or
                (math.isnan(a) and math.isnan(b))):
            yield "%s: new %r, golden %r" % (path, b, a)
    elif a != b:
        yield "%s: new %r, golden %r" % (path, b, a)


def main(golden, new):
    names = sorted(n for n in os.listdir(golden) if n.endswith(".json"))
    if not names:
        sys.exit("compare_figures: %s has no figures" % golden)
    found = 0
    for name in names:
        path = os.path.join(new, name)
        if not os.path.exists(path):
            print("%s: missing" % name)
            found += 1
            continue
        with open(os.path.join(golden, name)) as g, open(path) as n:
            for line in differences(json.load(g), json.load(n), name):
                print(line)
                found += 1
    print("compare_figures: %d files, %d differences" % (len(names), found))
    return 1 if found else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))
