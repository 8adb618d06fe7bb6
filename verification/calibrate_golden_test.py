#!/usr/bin/python3
"""calibrate_golden.py on a synthetic calibration folder with known answers: three seeds of a
one-table case, one of them shifted coherently (its golden test fails), and a column whose
sums of z^2 are known."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
GOLDEN_DIFF = sys.argv.pop(1) if len(sys.argv) > 1 else "golden-diff"


def write_case(folder, values, seed):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "t.tsv"), "w") as handle:
        handle.write("x\tS\tS_error\n")
        for i, v in enumerate(values):
            handle.write("%d\t%.12g\t%.12g\n" % (i, v, 1.0 / 2 ** 0.5))
    with open(os.path.join(folder, "summary.json"), "w") as handle:
        json.dump({"seed": seed}, handle)
    with open(os.path.join(folder, "run.json"), "w") as handle:
        json.dump({"seed": seed}, handle)


class GoldenCalibration(unittest.TestCase):
    def test_counts_failures_and_sums(self):
        with tempfile.TemporaryDirectory() as tmp:
            golden = os.path.join(tmp, "golden", "fake")
            write_case(golden, [0.0] * 50, 1)
            with open(os.path.join(golden, "compare.toml"), "w") as handle:
                handle.write('skip = ["x"]\n')
            cal = os.path.join(tmp, "cal", "fake")
            # z = value (errors 1/sqrt(2) on both sides): sums of z^2 50, 50 and 112.5.
            write_case(os.path.join(cal, "seed_1"), [0.0] * 50, 1)  # the golden run: left out
            write_case(os.path.join(cal, "seed_101"), [1.0, -1.0] * 25, 101)
            write_case(os.path.join(cal, "seed_201"), [-1.0, 1.0] * 25, 201)
            write_case(os.path.join(cal, "seed_301"), [1.5] * 50, 301)
            out = os.path.join(tmp, "g.json")
            subprocess.run([sys.executable, os.path.join(HERE, "calibrate_golden.py"),
                            "--golden-diff", GOLDEN_DIFF, "--calibration",
                            os.path.join(tmp, "cal"), "--golden", os.path.join(tmp, "golden"),
                            "--json", out, "--markdown", os.path.join(tmp, "g.md")],
                           check=True, capture_output=True)
            with open(out) as handle:
                case = json.load(handle)["cases"][0]
            self.assertEqual(case["seeds"], 3)
            self.assertEqual(case["failures"], 1)
            self.assertEqual([s["seed"] for s in case["failed_seeds"]], [301])
            column = [c for c in case["columns"] if c["column"] == "S"][0]
            self.assertAlmostEqual(column["mean_per_row"], (50 + 50 + 112.5) / 3 / 50, places=6)
            var = ((50 - 70.8333333) ** 2 * 2 + (112.5 - 70.8333333) ** 2) / 2
            self.assertAlmostEqual(column["implied_rows_per_dof"], var / 100, places=3)
            self.assertAlmostEqual(column["max_sum"], 112.5, places=6)


if __name__ == "__main__":
    unittest.main()
