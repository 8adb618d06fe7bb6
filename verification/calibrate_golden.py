#!/usr/bin/python3
"""The golden tests' false-failure rate, measured: every seed of a calibration folder (the
outputs of `verify --seed S`, as calibrate.py writes them without --prune) compared with
golden_data by golden-diff, as CTest compares the seed-1 run.

Run: calibrate_golden.py --golden-diff PATH --calibration DIR --golden GOLDEN_DATA
                         [--markdown F] [--json F]

Per case: how many seeds the golden test fails (95% Clopper-Pearson interval; the design is
1e-3 per case). Per statistical column: the sum of z^2 over its n rows, S, as a mean of S / n
(1 when the errors are right) and the rows per degree of freedom its spread implies,
K = var(S) / (2 n) (1 for independent rows; golden-diff's rows_per_dof should be at least it).
A seed whose outputs are those of the golden run itself (the golden seed) is left out.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibrate import clopper_pearson  # noqa: E402

CASE_RATE = 1e-3


def run_golden_diff(golden_diff, new, old):
    result = subprocess.run([golden_diff, new, old, "--chi2-report"], capture_output=True,
                            text=True)
    if result.returncode not in (0, 1):
        raise RuntimeError("golden-diff %s %s: exit %d: %s" % (new, old, result.returncode,
                                                               result.stderr.strip()))
    chi2, differences = [], []
    for line in result.stdout.splitlines():
        if line.startswith("chi2\t"):
            _, table, column, rows, total, k, limit = line.split("\t")
            chi2.append({"table": table, "column": column, "rows": int(rows),
                         "sum": float(total), "rows_per_dof": float(k), "limit": float(limit)})
        elif not line.startswith("golden-diff:"):
            differences.append(line)
    return result.returncode, chi2, differences


def golden_seed(golden_case):
    with open(os.path.join(golden_case, "summary.json")) as handle:
        return json.load(handle).get("seed")


def calibrate_case(golden_diff, case_dir, golden_case):
    skip_seed = golden_seed(golden_case)
    seeds, columns = [], {}
    for name in sorted(os.listdir(case_dir), key=lambda n: (len(n), n)):
        path = os.path.join(case_dir, name)
        match = re.fullmatch(r"seed_(\d+)", name)
        if not match or not os.path.isfile(os.path.join(path, "run.json")):
            continue
        seed = int(match.group(1))
        if seed == skip_seed:
            continue
        if not any(n.endswith(".tsv") and n != "checks.tsv" for n in os.listdir(path)):
            raise RuntimeError("%s holds no tables (a --prune calibration)" % path)
        rc, chi2, differences = run_golden_diff(golden_diff, path, golden_case)
        seeds.append({"seed": seed, "failed": rc == 1, "differences": differences})
        for c in chi2:
            key = (c["table"], c["column"])
            entry = columns.setdefault(key, {"table": c["table"], "column": c["column"],
                                             "rows": c["rows"], "rows_per_dof": c["rows_per_dof"],
                                             "limit": c["limit"], "sums": []})
            entry["sums"].append(c["sum"])
    out = []
    for entry in columns.values():
        sums, n = entry.pop("sums"), entry["rows"]
        m = len(sums)
        mean = sum(sums) / m
        var = sum((s - mean) ** 2 for s in sums) / (m - 1) if m > 1 else float("nan")
        entry.update({"seeds": m, "mean_per_row": mean / n,
                      "mean_per_row_error": math.sqrt(var / m) / n if m > 1 else float("nan"),
                      "implied_rows_per_dof": var / (2 * n) if m > 1 else float("nan"),
                      "max_sum": max(sums),
                      # A shift of the whole column by s errors in one run adds s^2 / 2 to each
                      # row's mean z^2 (z's error is both runs'): caught on average from here.
                      "shift_caught_from": math.sqrt(max(0.0, 2 * (entry["limit"] - mean) / n))})
        out.append(entry)
    failures = sum(s["failed"] for s in seeds)
    lo, hi = clopper_pearson(failures, len(seeds)) if seeds else (float("nan"),) * 2
    return {"seeds": len(seeds), "failures": failures, "interval": [lo, hi],
            "failed_seeds": [s for s in seeds if s["failed"]], "columns": out}


def markdown(result):
    lines = ["# Calibration of the golden tests", "",
             "How often `golden-diff` fails a run at another seed against `golden_data` (the "
             "golden test's comparison; design: a false-failure rate of 1e-3 per case), and "
             "whether each column's sum of z² spreads as its χ² test assumes. Made by "
             "`verification/calibrate_golden.py` on the calibration seeds of "
             "`verification/CALIBRATION.md` (outputs with their tables).", "",
             "K implied = var(Σz²) / (2 rows): the rows per degree of freedom the spread shows "
             "(1 for independent rows; a column's `rows_per_dof` should be at least it). Mean "
             "Σz² / rows is 1 when both runs' errors are right. Shift caught from: the shift of a "
             "whole column, in units of its error, at which its mean Σz² reaches the limit "
             "(sqrt(2 (limit - mean Σz²) / rows)): the χ² test's power against a coherent "
             "shift.", ""]
    for case in result["cases"]:
        lo, hi = case["interval"]
        lines += ["## `%s`" % case["case"], "",
                  "%d seeds; golden test failed in %d (95%%: %.3f-%.3f; design %g)." % (
                      case["seeds"], case["failures"], lo, hi, CASE_RATE), ""]
        for s in case["failed_seeds"]:
            lines.append("* seed %d: %s" % (s["seed"], "; ".join(s["differences"][:3])))
        if case["failed_seeds"]:
            lines.append("")
        lines += ["| table | column | rows | mean Σz²/rows | K implied | rows_per_dof | "
                  "max Σz² / limit | shift caught from |", "|---|---|---|---|---|---|---|---|"]
        for c in sorted(case["columns"], key=lambda c: (c["table"], c["column"])):
            lines.append("| %s | %s | %d | %.3f ± %.3f | %.2f | %g | %.1f / %.1f | %.1f |" % (
                c["table"], c["column"], c["rows"], c["mean_per_row"], c["mean_per_row_error"],
                c["implied_rows_per_dof"], c["rows_per_dof"], c["max_sum"], c["limit"],
                c["shift_caught_from"]))
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--golden-diff", required=True)
    parser.add_argument("--calibration", required=True)
    parser.add_argument("--golden", required=True)
    parser.add_argument("--markdown")
    parser.add_argument("--json")
    args = parser.parse_args(argv)
    cases = []
    for case in sorted(os.listdir(args.calibration)):
        case_dir = os.path.join(args.calibration, case)
        golden_case = os.path.join(args.golden, case)
        if not os.path.isdir(case_dir) or not os.path.isfile(
                os.path.join(golden_case, "compare.toml")):
            continue
        result = calibrate_case(args.golden_diff, case_dir, golden_case)
        result["case"] = case
        cases.append(result)
        print("%s: %d of %d seeds fail the golden test" % (case, result["failures"],
                                                           result["seeds"]), file=sys.stderr)
    result = {"cases": cases}
    if args.markdown:
        with open(args.markdown, "w") as handle:
            handle.write(markdown(result))
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(result, handle, indent=1, sort_keys=True)
            handle.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
