#!/usr/bin/python3
"""Tests of calibrate.py on known answers: the summarizer on a synthetic calibration folder
(known failure counts, pulls, thresholds), its statistics against reference values (computed
once with scipy, stored here), and the runner with a fake verify (skip of complete seeds,
cleanup of partial ones, interruption, bad exit codes). Run by CTest (label unit)."""
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import calibrate  # noqa: E402

# Thresholds as verify writes them: z_threshold(rate, scores, dof) (scipy: t.isf(rate/2/scores)).
T_A = 4.3257428091931205  # rate 2.5e-4, 1 score, dof 23
T_C = 5.252327130887279  # rate 2.5e-4, 10 scores, dof 23
T_D = 5.3062562751991  # rate 2.5e-4, 1 score, dof 11
N = 40
A_FAIL = {5, 17, 30}
D_MISS = {3, 9}
W = [1.0, -1.5, 2.0, -2.5]


def a_pull(i):
    return 8.0 if i in A_FAIL else ((i * 7) % 13 - 6) / 3.0


def b_pull(i):
    return 2.0 + (1.0 if i % 2 == 0 else -1.0)


def check(quantity, measured, error, expected, systematic, threshold, power, note=""):
    sigma = math.hypot(error, systematic)
    z = (measured - expected) / sigma
    fails = abs(z) > threshold
    passed = fails if power else not fails
    return {"quantity": quantity, "measured": measured, "error": error, "expected": expected,
            "systematic": systematic, "z": z, "threshold": threshold, "power": power,
            "passed": passed, "note": note}


def write_seed(folder, seed, checks, exit_code, version="abc1234"):
    os.makedirs(folder)
    if exit_code in (0, 1):
        summary = {"case": "fake_a", "version": version, "checks": checks,
                   "passed": all(c["passed"] for c in checks)}
        with open(os.path.join(folder, "summary.json"), "w") as handle:
            json.dump(summary, handle)
        with open(os.path.join(folder, "checks.tsv"), "w") as handle:
            handle.write("# one row per check\n")
            handle.write("measured\terror\texpected\tsystematic\tz\tthreshold\tpower\tpassed\n")
            for c in checks:
                handle.write("\t".join("%.10g" % v for v in (
                    c["measured"], c["error"], c["expected"], c["systematic"], c["z"],
                    c["threshold"], float(c["power"]), float(c["passed"]))) + "\n")
    with open(os.path.join(folder, "run.json"), "w") as handle:
        json.dump({"case": "fake_a", "seed": seed, "scale": "quick", "threads": 1,
                   "exit_code": exit_code, "wall_time_s": 10.0}, handle)


def synthetic(root):
    """fake_a: 40 seeds with checks of known statistics, one seed with an internal error, a
    partial folder and a folder without run.json (both ignored). fake_b: listed, never run."""
    with open(os.path.join(root, "cases.json"), "w") as handle:
        json.dump({"cases": ["fake_a", "fake_b"]}, handle)
    case = os.path.join(root, "fake_a")
    for i in range(N):
        seed = 1 + 100 * i
        checks = [
            check("A: ordinary", 1.0 + 0.01 * a_pull(i), 0.01, 1.0, 0.0, T_A, False,
                  "error from 24 realizations"),
            check("B: with a systematic", 5.0 + 0.1 * b_pull(i), 0.1, 5.0, 0.05, T_A, False),
            check("C: worst | bins", W[i % 4], 1.0, 0.0, 0.0, T_C, False,
                  "worst of 10 z-scores (Bonferroni)"),
            check("POWER D", 1.0 if i in D_MISS else 20.0 + i, 1.0, 0.0, 0.0, T_D, True),
            check("POWER E", T_A + 1.0 + i, 1.0, 0.0, 0.0, T_A, True),
        ]
        write_seed(os.path.join(case, "seed_%d" % seed), seed, checks,
                   0 if all(c["passed"] for c in checks) else 1)
    write_seed(os.path.join(case, "seed_4001"), 4001, [], 3)
    os.makedirs(os.path.join(case, "seed_4101.partial"))
    os.makedirs(os.path.join(case, "seed_4201"))  # no run.json: not complete


def c_violations(case):
    return case["violations"]


def mean_sd(values):
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


class Statistics(unittest.TestCase):
    def test_clopper_pearson(self):  # reference: scipy.stats.beta.ppf
        for (k, n), (lo, hi) in {(0, 40): (0.0, 0.08809730287880237),
                                 (2, 40): (0.006113646599350838, 0.16919686395941763),
                                 (3, 40): (0.01574217985104153, 0.20386474873289895),
                                 (4, 41): (0.027227466798360835, 0.2313145493094612),
                                 (0, 100): (0.0, 0.03621669264517641),
                                 (1, 100): (0.00025314603297742064, 0.054459385392080645)}.items():
            got = calibrate.clopper_pearson(k, n)
            self.assertAlmostEqual(got[0], lo, delta=1e-12)
            self.assertAlmostEqual(got[1], hi, delta=1e-12)

    def test_tails(self):  # reference: scipy.stats.t.sf, norm.sf; closed forms
        self.assertAlmostEqual(calibrate.t_sf(1.0, 1), 0.25, delta=1e-15)
        t = 1.7
        self.assertAlmostEqual(calibrate.t_sf(t, 2), 0.5 - t / (2 * math.sqrt(t * t + 2)),
                               delta=1e-15)
        for t, dof, ref in [(3.886708996, 31, 0.00024999999986604385),
                            (5.999159995, 23, 2.032520326702106e-06),
                            (30.0, 23, 3.0228338130986416e-20),
                            (4.0, None, 3.167124183311986e-05)]:
            self.assertAlmostEqual(calibrate.t_sf(t, dof) / ref, 1.0, delta=1e-12)
        self.assertAlmostEqual(calibrate.binomial_sf(4, 41, 7.5e-4) / 3.133906122310062e-08, 1.0,
                               delta=1e-9)

    def test_design_from_real_thresholds(self):  # as written by verify (boltzmann_profile)
        dof, rate = calibrate.identify_design(3.8867089958059076, 1)
        self.assertEqual(dof, 31)
        self.assertAlmostEqual(rate, 5e-4, delta=1e-12)
        dof, rate = calibrate.identify_design(5.999159995307728, 123)
        self.assertEqual(dof, 23)
        self.assertAlmostEqual(rate, 5e-4, delta=1e-12)
        self.assertIsNone(calibrate.identify_design(4.0, 1))


class Summarizer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        root = cls.tmp.name
        synthetic(root)
        md, js = os.path.join(root, "C.md"), os.path.join(root, "c.json")
        cls.rc = calibrate.main(["--summarize", root, "--markdown", md, "--json", js,
                                 "--fail-on-violations"])
        with open(js) as handle:
            cls.summary = json.load(handle)
        with open(md) as handle:
            cls.markdown = handle.read()
        cls.case = cls.summary["cases"][0]
        cls.checks = {c["name"]: c for c in cls.case["checks"]}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_case(self):
        self.assertEqual(self.rc, 1)  # violations present
        self.assertEqual(c_violations(self.case), [
            "internal error (exit 3) at seeds 4001",
            "the case fails more often than designed: 4 of 41, design 0.00075, binomial p = 3.1e-08"])
        self.assertEqual(self.summary["calibrated"], ["fake_a"])
        self.assertEqual(self.summary["not_calibrated"], ["fake_b"])
        c = self.case
        self.assertEqual(c["seed_count"], N + 1)
        self.assertEqual(c["seeds"], [1 + 100 * i for i in range(N + 1)])
        self.assertEqual(c["versions"], ["abc1234"])
        self.assertEqual(c["internal_errors"], [4001])
        self.assertAlmostEqual(c["wall_time_total_s"], 410.0)
        self.assertEqual(c["false_failures"], 4)  # 3 of check A + the internal error
        self.assertAlmostEqual(c["false_failure_ci95"][0], 0.027227466798360835, delta=1e-12)
        self.assertAlmostEqual(c["false_failure_ci95"][1], 0.2313145493094612, delta=1e-12)
        self.assertAlmostEqual(c["design_rate"], 7.5e-4, delta=1e-10)  # scipy isf: 1e-8
        self.assertEqual(c["seeds_with_a_power_check_not_firing"], 2)
        self.assertEqual(list(self.checks), ["A: ordinary", "B: with a systematic",
                                             "C: worst | bins", "POWER D", "POWER E"])

    def test_fitted_rate(self):  # z of a calibrated t_23 check: the design rate
        self.assertAlmostEqual(calibrate.fitted_tail(0.0, math.sqrt(23 / 21), T_A, 23) / 2.5e-4,
                               1.0, delta=1e-7)
        a = self.checks["A: ordinary"]
        m, sd = mean_sd([a_pull(i) for i in range(N)])
        self.assertAlmostEqual(a["tail_rate_fit"],
                               calibrate.fitted_tail(m, sd, T_A, 23), delta=1e-12)

    def test_ordinary(self):
        a = self.checks["A: ordinary"]
        self.assertEqual((a["seeds"], a["failures"]), (N, 3))
        self.assertAlmostEqual(a["failure_ci95"][0], 0.01574217985104153, delta=1e-12)
        self.assertAlmostEqual(a["failure_ci95"][1], 0.20386474873289895, delta=1e-12)
        self.assertEqual(a["dof"], 23)
        self.assertAlmostEqual(a["design_rate"], 2.5e-4, delta=1e-10)
        self.assertEqual(a["design_method"], "Student t, dof 23")
        self.assertAlmostEqual(a["binomial_p"] / 1.533078695991244e-07, 1.0, delta=1e-6)
        m, sd = mean_sd([a_pull(i) for i in range(N)])
        self.assertAlmostEqual(a["pull_mean"], m, delta=1e-7)
        self.assertAlmostEqual(a["pull_sd"], sd, delta=1e-7)
        self.assertAlmostEqual(a["pull_mean_se"], sd / math.sqrt(N), delta=1e-7)
        self.assertAlmostEqual(a["pull_sd_expected"], math.sqrt(23 / 21), delta=1e-12)
        self.assertFalse(a["systematic"])
        self.assertEqual(len(a["violations"]), 1)
        self.assertIn("fails more often than designed: 3 of 40", a["violations"][0])
        self.assertIn("errors underestimated", a["flags"][1])  # three pulls of 8

    def test_systematic(self):
        b = self.checks["B: with a systematic"]
        self.assertEqual(b["failures"], 0)
        self.assertTrue(b["systematic"])
        self.assertAlmostEqual(b["systematic_over_error"], 0.5, delta=1e-9)
        m, sd = mean_sd([b_pull(i) for i in range(N)])
        self.assertAlmostEqual(b["pull_mean"], m, delta=1e-7)
        self.assertAlmostEqual(b["pull_sd"], sd, delta=1e-7)
        self.assertEqual(len(b["flags"]), 2)
        self.assertEqual(b["violations"], [])  # pulls are warnings
        self.assertIn("systematic allowance 0.50 error: beyond it, excess 1.50 +- 0.16",
                      b["flags"][0])
        self.assertIn("errors overestimated", b["flags"][1])

    def test_worst_of(self):
        c = self.checks["C: worst | bins"]
        self.assertTrue(c["worst_of"])
        self.assertEqual(c["scores"], "10")
        self.assertAlmostEqual(c["design_rate"], 2.5e-4, delta=1e-10)
        self.assertEqual(c["failures"], 0)
        self.assertAlmostEqual(c["worst_p_mean"], 0.6017913364639005, delta=1e-8)
        self.assertAlmostEqual(c["worst_p_mean_se"], 0.04944789570732562, delta=1e-8)
        self.assertEqual(c["flags"], [])

    def test_power(self):
        d, e = self.checks["POWER D"], self.checks["POWER E"]
        self.assertEqual(d["failures"], 2)
        self.assertEqual(d["dof"], 11)
        self.assertAlmostEqual(d["min_abs_z"], 1.0)
        self.assertAlmostEqual(d["threshold_plus_3"], T_D + 3.0, delta=1e-8)
        self.assertEqual(d["flags"], ["did not fire in 2 of 40 seeds"])
        self.assertEqual(d["violations"], d["flags"])
        self.assertEqual(e["failures"], 0)
        self.assertAlmostEqual(e["min_abs_z"], T_A + 1.0, delta=1e-8)
        self.assertEqual(len(e["flags"]), 1)
        self.assertIn("thin power margin", e["flags"][0])
        # z of E: T_A + 1 + i, i = 0 .. 39: mean T_A + 20.5, sd sqrt((40^2 - 1) / 12 40 / 39)
        sd = math.sqrt((40 ** 2 - 1) / 12 * 40 / 39)
        self.assertAlmostEqual(e["z_sd"], sd, delta=1e-7)
        scale = sd / math.sqrt(23 / 21)
        miss = 1 - calibrate.t_sf(-20.5 / scale, 23) - calibrate.t_sf((2 * T_A + 20.5) / scale, 23)
        self.assertAlmostEqual(e["tail_rate_fit"] / miss, 1.0, delta=1e-6)
        self.assertEqual(e["min_abs_z_seed"], 1)
        self.assertEqual(d["min_abs_z_seed"], 1 + 100 * min(D_MISS))
        self.assertIsNone(self.checks["C: worst | bins"]["tail_rate_fit"])
        self.assertEqual(e["violations"], [])

    def test_markdown(self):
        self.assertIn("**Calibrated:** `fake_a` (41 seeds).", self.markdown)
        self.assertIn("**Not calibrated yet:** `fake_b`.", self.markdown)
        self.assertIn("| C: worst \\| bins | ordinary, worst of 10 | 0 / 40 |", self.markdown)
        self.assertIn("| A: ordinary | ordinary | 3 / 40 | 0.016-0.204 |", self.markdown)
        self.assertIn("verify version abc1234", self.markdown)
        self.assertIn("0:06:50", self.markdown)  # 41 x 10 s
        self.assertIn("**VIOLATION: did not fire in 2 of 40 seeds**", self.markdown)
        for line in self.markdown.splitlines():  # every table row has its 10 cells
            if line.startswith("| A") or line.startswith("| POWER"):
                self.assertEqual(line.replace("\\|", "").count("|"), 12, line)


FAKE_VERIFY = r'''#!/usr/bin/python3
import json, os, sys, time
args = sys.argv[1:]
if args == ["--list"]:
    print("fake_a   a fake case")
    sys.exit(0)
opt = {a: b for a, b in zip(args, args[1:] + [""]) if a.startswith("--")}
log = os.environ["FAKE_LOG"]
with open(log, "a") as handle:
    handle.write(opt["--seed"] + "\n")
seed = int(opt["--seed"])
if seed == int(os.environ.get("FAKE_BAD_SEED", "-1")):
    sys.stderr.write("fake: bad usage\n")
    sys.exit(2)
time.sleep(float(os.environ.get("FAKE_SLEEP", "0")))
out = opt["--out"]
os.makedirs(out, exist_ok=True)
open(os.path.join(out, "table.tsv"), "w").write("x\n1\n")  # what --prune removes
passed = seed % 200 != 101
z = 1.0 if passed else 9.0
with open(os.path.join(out, "checks.tsv"), "w") as handle:
    handle.write("# c\nmeasured\terror\texpected\tsystematic\tz\tthreshold\tpower\tpassed\n")
    handle.write("%g\t1\t0\t0\t%g\t4.3257428091931205\t0\t%d\n" % (z, z, passed))
with open(os.path.join(out, "summary.json"), "w") as handle:
    json.dump({"version": "fake", "passed": passed, "checks": [
        {"quantity": "q", "measured": z, "error": 1.0, "expected": 0.0, "systematic": 0.0,
         "z": z, "threshold": 4.3257428091931205, "power": False, "passed": passed}]}, handle)
sys.exit(0 if passed else 1)
'''


class ExactChecks(unittest.TestCase):
    def test_an_exact_check_has_no_pulls_and_no_nonfinite_flag(self):
        # A watchdog-style check: measured 1 or 0 against 1, error 0, z -inf when it fires.
        entries = []
        for seed, (measured, z) in enumerate([(0.0, -math.inf), (0.0, -math.inf), (0.0, -math.inf)]):
            row = {"measured": measured, "error": 0.0, "expected": 1.0, "systematic": 0.0,
                   "z": z, "threshold": 0.5, "power": 1.0, "passed": 1.0}
            entries.append((seed, {"power": True, "note": ""}, row))
        result = calibrate.summarize_check("POWER watchdog", entries)
        self.assertTrue(result["exact"])
        self.assertEqual(result["nonfinite"], 0)
        self.assertFalse(any("non-finite" in f for f in result["flags"]))
        # An ordinary check whose error is NaN at one seed is still flagged.
        entries[0][2].update(error=math.nan, power=0.0)
        for e in entries:
            e[1]["power"] = False
        entries[1][2]["error"] = 1.0
        entries[2][2]["error"] = 1.0
        self.assertEqual(calibrate.summarize_check("q", entries)["nonfinite"], 1)


class Runner(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.verify = os.path.join(self.tmp.name, "fake_verify")
        with open(self.verify, "w") as handle:
            handle.write(FAKE_VERIFY)
        os.chmod(self.verify, 0o755)
        self.out = os.path.join(self.tmp.name, "cal")
        self.log = os.path.join(self.tmp.name, "log")
        self.env = dict(os.environ, FAKE_LOG=self.log)

    def tearDown(self):
        self.tmp.cleanup()

    def run_calibrate(self, *extra, env=None, wait=True):
        command = [sys.executable, os.path.join(HERE, "calibrate.py"), "--verify", self.verify,
                   "--cases", "fake_a", "--out", self.out] + list(extra)
        process = subprocess.Popen(command, env=env or self.env, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True)
        if not wait:
            return process
        stdout, stderr = process.communicate(timeout=120)
        return process.returncode, stderr

    def invocations(self):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as handle:
            return [int(line) for line in handle]

    def folders(self):
        return sorted(os.listdir(os.path.join(self.out, "fake_a")))

    def test_runs_skips_and_resumes(self):
        rc, err = self.run_calibrate("--seeds", "3", "--dry-run")
        self.assertEqual(rc, 0, err)
        self.assertIn("3 seeds to run (0 done) x  120.0 s (estimated) = 0:06:00", err)
        self.assertEqual(self.invocations(), [])
        self.assertFalse(os.path.exists(self.out))  # a dry run writes nothing
        rc, err = self.run_calibrate("--seeds", "3")
        self.assertEqual(rc, 0, err)
        self.assertIn("3 seeds to run (0 done)", err)
        self.assertIn("ETA", err)
        self.assertEqual(self.invocations(), [1, 101, 201])
        self.assertEqual(self.folders(), ["seed_1", "seed_101", "seed_201"])
        with open(os.path.join(self.out, "fake_a", "seed_101", "run.json")) as handle:
            self.assertEqual(json.load(handle)["exit_code"], 1)  # a failing seed is a result
        os.makedirs(os.path.join(self.out, "fake_a", "seed_301.partial"))  # interrupted before
        rc, err = self.run_calibrate("--seeds", "4", "--markdown",
                                     os.path.join(self.tmp.name, "C.md"))
        self.assertEqual(rc, 0, err)
        self.assertIn("1 seeds to run (3 done) x    0.", err)  # measured over the 3 done
        self.assertIn("(measured over 3)", err)
        self.assertEqual(self.invocations(), [1, 101, 201, 301])
        self.assertEqual(self.folders(), ["seed_1", "seed_101", "seed_201", "seed_301"])
        with open(os.path.join(self.out, "plan.json")) as handle:
            self.assertEqual(json.load(handle)["fake_a"]["seeds"], [1, 101, 201, 301])
        summary = calibrate.summarize(self.out)
        self.assertEqual(summary["cases"][0]["checks"][0]["failures"], 2)  # seeds 101 and 301

    def test_prune_keeps_what_the_summary_reads(self):
        rc, err = self.run_calibrate("--seeds", "2", "--prune")
        self.assertEqual(rc, 0, err)
        for folder in self.folders():
            self.assertEqual(sorted(os.listdir(os.path.join(self.out, "fake_a", folder))),
                             ["checks.tsv", "run.json", "summary.json"])
        self.assertEqual(calibrate.summarize(self.out)["cases"][0]["checks"][0]["failures"], 1)

    def test_interrupted(self):
        env = dict(self.env, FAKE_SLEEP="1.0")
        process = self.run_calibrate("--seeds", "5", env=env, wait=False)
        deadline = time.time() + 60
        while time.time() < deadline and len(self.invocations()) < 2:
            time.sleep(0.05)
        time.sleep(0.3)  # seed 1 complete, seed 101 running
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=60)
        self.assertEqual(process.returncode, 130, stderr)
        self.assertIn("interrupted", stderr)
        self.assertEqual(self.folders(), ["seed_1"])  # no partial folder left
        rc, err = self.run_calibrate("--seeds", "2")
        self.assertEqual(rc, 0, err)
        self.assertEqual(self.folders(), ["seed_1", "seed_101"])

    def test_bad_usage_stops(self):
        env = dict(self.env, FAKE_BAD_SEED="101")
        rc, err = self.run_calibrate("--seeds", "3", env=env)
        self.assertEqual(rc, 2)
        self.assertIn("exit code 2: fake: bad usage", err)
        self.assertEqual(self.folders(), ["seed_1"])

    def test_unknown_case(self):
        command = [sys.executable, os.path.join(HERE, "calibrate.py"), "--verify", self.verify,
                   "--cases", "nope", "--seeds", "1", "--out", self.out]
        result = subprocess.run(command, env=self.env, capture_output=True, text=True)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("unknown case nope", result.stderr)


if __name__ == "__main__":
    unittest.main()
