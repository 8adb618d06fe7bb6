#!/usr/bin/env python3
"""Whether the calibration still describes a verify build: its checks at kept seeds, byte for byte.

The calibration (CALIBRATION.md) was run by the versions its seeds name. A later version whose
checks.tsv is the same at those seeds (every number, the version comment aside) computes the
same checks from the same trajectories, so the measured rates are its own. This runs VERIFY at
the first kept seeds of each case and compares; it writes a Markdown report and exits 1 if any
case differs (then the case needs calibrating again).

Usage: calibration_holds.py --verify VERIFY [--calibration verification/calibration]
                            [--seeds 2] [--threads 2] [--markdown FILE]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from calibrate import run_seed  # noqa: E402  (the harness's own way to run one seed)


def numbers(path):
    """The table without its comment lines (which carry the version)."""
    with open(path, encoding="utf-8") as table:
        return [line for line in table if not line.startswith("#")]


def kept_seeds(case_dir):
    seeds = [int(m.group(1)) for m in (re.fullmatch(r"seed_(\d+)", n) for n in os.listdir(case_dir))
             if m and os.path.isfile(os.path.join(case_dir, m.group(0), "checks.tsv"))]
    return sorted(seeds)


def version_of(verify):
    return subprocess.run([verify, "--version"], capture_output=True, text=True,
                          check=True).stdout.strip()


def check_case(verify, case_dir, case, seeds, threads, work):
    rows = []
    for seed in seeds:
        kept = os.path.join(case_dir, f"seed_{seed}")
        run = run_seed(verify, work, case, seed, threads, "quick")
        out = os.path.join(work, case, f"seed_{seed}")
        with open(os.path.join(kept, "summary.json"), encoding="utf-8") as summary:
            calibrated_by = json.load(summary).get("version", "?")
        fresh = os.path.join(out, "checks.tsv")
        same = os.path.isfile(fresh) and numbers(fresh) == numbers(os.path.join(kept, "checks.tsv"))
        rows.append({"seed": seed, "calibrated_by": calibrated_by, "same": same,
                     "exit": run.get("exit_code", -1)})
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--verify", required=True)
    parser.add_argument("--calibration", default="verification/calibration")
    parser.add_argument("--seeds", type=int, default=2, help="kept seeds per case to rerun")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--markdown")
    args = parser.parse_args()
    if args.seeds < 1 or args.threads < 1:
        print("calibration_holds: --seeds and --threads must be at least 1", file=sys.stderr)
        return 2
    version = version_of(args.verify)
    results = {}
    with tempfile.TemporaryDirectory() as work:
        for case in sorted(os.listdir(args.calibration)):
            case_dir = os.path.join(args.calibration, case)
            if not os.path.isdir(case_dir) or not kept_seeds(case_dir):
                continue
            seeds = kept_seeds(case_dir)[:args.seeds]
            results[case] = check_case(args.verify, case_dir, case, seeds, args.threads, work)
            print(f"{case}: " + ", ".join(f"seed {r['seed']} {'same' if r['same'] else 'DIFFERS'}"
                                          for r in results[case]), file=sys.stderr)
    lines = ["# Does the calibration hold for the current verify?", "",
             f"Written by `verification/calibration_holds.py` for {version}: each case's checks.tsv "
             "at its first kept calibration seeds, rerun and compared number for number with the "
             "kept one (the version comment aside). The same checks from the same trajectories "
             "mean the rates of [CALIBRATION.md](CALIBRATION.md) are this version's too.", "",
             "| case | seed | calibrated by | checks.tsv |", "|---|---|---|---|"]
    for case, rows in results.items():
        for r in rows:
            lines.append(f"| {case} | {r['seed']} | {r['calibrated_by']} | "
                         f"{'the same' if r['same'] else 'differs (exit %d)' % r['exit']} |")
    if args.markdown:
        with open(args.markdown, "w", encoding="utf-8") as out:
            out.write("\n".join(lines) + "\n")
    else:
        print("\n".join(lines))
    return 0 if all(r["same"] for rows in results.values() for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
