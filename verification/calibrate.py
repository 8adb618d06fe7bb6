#!/usr/bin/python3
"""Calibration of the verify cases: run each case over many seeds, then measure how often each
check fails against the false-failure rate its threshold was designed for.

Run:        calibrate.py --verify PATH --cases all|NAME[,NAME] --seeds N [--first-seed S]
                         --out DIR [--threads T] [--prune] [--dry-run]
                         [--markdown F --json F [--fail-on-violations]]
Summarize:  calibrate.py --summarize DIR --markdown F --json F [--fail-on-violations]

Seed i (i = 0 .. N-1) is first_seed + 100 i: the cases key their sub-ensembles by seed + k
(k <= 11) and 2 seed (+ 1), so consecutive seeds would share random keys between seeds.
Each seed runs into DIR/CASE/seed_S.partial and is renamed to DIR/CASE/seed_S when complete
(run.json written last): a seed whose folder exists is skipped, so an interrupted run resumes.
"""
import argparse
import datetime
import fcntl
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time

SEED_STRIDE = 100
# Seconds per seed at --threads 1, quick scale, when DIR holds no measurement of the case yet:
# boltzmann_profile and equipartition_r1 measured on an idle 2-core machine (11 s, 13-20 s),
# the others guessed from the 2-core times of verification/README.md. Measured times replace them.
ESTIMATED_SECONDS = {
    "boltzmann_profile": 11.0,
    "equipartition_r1": 20.0,
    "r1_equilibrium": 220.0,
    "scaling_collapse_g": 220.0,
    "steady_state_balance": 40.0,
    "stability": 60.0,
}
DEFAULT_ESTIMATE = 120.0
CASE_FALSE_FAILURE_RATE = 1e-3  # the design rate per case (cases.hpp)
FLAG_P = 0.01  # one-sided binomial p below which a check fails more often than designed
FLAG_SIGMAS = 3.0  # pull mean / sd flagged this many standard errors away from expectation


def log(message):
    print("[calibrate] " + message, file=sys.stderr, flush=True)


def hms(seconds):
    seconds = int(round(max(0.0, seconds)))
    return "%d:%02d:%02d" % (seconds // 3600, seconds // 60 % 60, seconds % 60)


def seed_list(count, first):
    return [first + SEED_STRIDE * i for i in range(count)]


# ---------------------------------------------------------------------------------------------
# Running


def list_cases(verify):
    out = subprocess.run([verify, "--list"], check=True, capture_output=True, text=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def seed_dir(out, case, seed):
    return os.path.join(out, case, "seed_%d" % seed)


def complete_runs(out, case):
    """run.json of every complete seed folder of a case."""
    runs = []
    case_dir = os.path.join(out, case)
    if not os.path.isdir(case_dir):
        return runs
    for name in os.listdir(case_dir):
        path = os.path.join(case_dir, name)
        if re.fullmatch(r"seed_\d+", name) and os.path.isfile(os.path.join(path, "run.json")):
            with open(os.path.join(path, "run.json")) as handle:
                runs.append(json.load(handle))
    return runs


def is_complete(out, case, seed):
    return os.path.isfile(os.path.join(seed_dir(out, case, seed), "run.json"))


def write_json_atomically(path, data):
    tmp = path + ".tmp"
    with open(tmp, "w") as handle:
        json.dump(data, handle, indent=2, sort_keys=True)
        handle.write("\n")
    os.replace(tmp, path)


class Interrupted(Exception):
    pass


KEPT_FILES = ("run.json", "summary.json", "checks.tsv")  # what the summary reads (--prune)


def prune(directory):
    """Removes everything but KEPT_FILES from a seed folder (tables, plots, logs)."""
    for name in os.listdir(directory):
        if name not in KEPT_FILES:
            path = os.path.join(directory, name)
            shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)


def run_seed(verify, out, case, seed, threads, scale, keep_only_checks=False):
    """Runs one seed into a temporary folder, renames it when complete. Returns its run.json."""
    final = seed_dir(out, case, seed)
    tmp = final + ".partial"
    if os.path.exists(tmp):
        shutil.rmtree(tmp)  # left by an interrupted run
    if os.path.exists(final):  # a folder without run.json: never complete
        shutil.rmtree(final)
    os.makedirs(tmp)
    command = [verify, "--case", case, "--scale", scale, "--seed", str(seed),
               "--threads", str(threads), "--quiet", "--out", tmp]
    started = datetime.datetime.now(datetime.timezone.utc)
    start = time.monotonic()
    with open(os.path.join(tmp, "stdout.txt"), "w") as so, \
            open(os.path.join(tmp, "stderr.txt"), "w") as se:
        process = subprocess.Popen(command, stdout=so, stderr=se)
        try:
            rc = process.wait()
        except BaseException:
            process.terminate()
            try:
                process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
            shutil.rmtree(tmp, ignore_errors=True)
            raise
    wall = time.monotonic() - start
    if rc < 0 or rc >= 128:  # killed by a signal (Ctrl-C reaches verify too): not a result
        shutil.rmtree(tmp, ignore_errors=True)
        raise Interrupted("verify --seed %d ended by a signal (exit code %d)" % (seed, rc))
    if rc not in (0, 1, 3):
        with open(os.path.join(tmp, "stderr.txt")) as handle:
            err = handle.read().strip()
        shutil.rmtree(tmp, ignore_errors=True)
        raise RuntimeError("verify --case %s --seed %d: exit code %d: %s" % (case, seed, rc, err))
    run = {"case": case, "seed": seed, "scale": scale, "threads": threads, "exit_code": rc,
           "wall_time_s": wall, "started_utc": started.isoformat(timespec="seconds"),
           "command": " ".join(["verify"] + command[1:-2])}
    if rc in (0, 1):
        problem = result_problem(tmp, rc)
        if problem:
            shutil.rmtree(tmp, ignore_errors=True)
            raise RuntimeError("verify --case %s --seed %d: %s" % (case, seed, problem))
    write_json_atomically(os.path.join(tmp, "run.json"), run)
    if keep_only_checks:
        prune(tmp)
    os.rename(tmp, final)
    return run


def result_problem(directory, rc):
    """What is wrong with a verify output folder (None if it is a complete result)."""
    try:
        with open(os.path.join(directory, "summary.json")) as handle:
            summary = json.load(handle)
        rows = read_checks_tsv(os.path.join(directory, "checks.tsv"))
    except (OSError, ValueError) as error:
        return "incomplete output: %s" % error
    if len(rows) != len(summary.get("checks", [])):
        return "checks.tsv has %d rows, summary.json %d checks" % (len(rows),
                                                                  len(summary["checks"]))
    if bool(summary.get("passed")) != (rc == 0):
        return "exit code %d but summary.json passed = %s" % (rc, summary.get("passed"))
    return None


def per_seed_seconds(out, case, threads):
    runs = [r for r in complete_runs(out, case) if r.get("threads") == threads]
    if runs:
        return sum(r["wall_time_s"] for r in runs) / len(runs), "measured over %d" % len(runs)
    estimate = ESTIMATED_SECONDS.get(case, DEFAULT_ESTIMATE) / min(threads, 2)
    return estimate, "estimated"


def command_run(args):
    verify = os.path.abspath(args.verify)
    known = list_cases(verify)
    cases = known if args.cases == "all" else args.cases.split(",")
    for case in cases:
        if case not in known:
            sys.exit("calibrate: --cases: unknown case %s (valid: %s)" % (case, ", ".join(known)))
    if args.seeds < 1:
        sys.exit("calibrate: --seeds must be >= 1")
    seeds = seed_list(args.seeds, args.first_seed)
    todo, speed = [], {}
    log("plan (%s scale, --threads %d, seeds %s):" % (args.scale, args.threads,
                                                       describe_seeds(seeds)))
    total = 0.0
    for case in cases:
        missing = [s for s in seeds if not is_complete(args.out, case, s)]
        seconds, how = per_seed_seconds(args.out, case, args.threads)
        speed[case] = seconds
        total += seconds * len(missing)
        log("  %-22s %4d seeds to run (%d done) x %6.1f s (%s) = %s" % (
            case, len(missing), len(seeds) - len(missing), seconds, how,
            hms(seconds * len(missing))))
    log("  total %s" % hms(total))
    if args.dry_run:
        return 0
    os.makedirs(args.out, exist_ok=True)
    lock = open(os.path.join(args.out, ".lock"), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        sys.exit("calibrate: another calibrate.py is running in %s" % args.out)
    write_json_atomically(os.path.join(args.out, "cases.json"), {"cases": known})
    plan_path = os.path.join(args.out, "plan.json")
    plan = {}
    if os.path.exists(plan_path):
        with open(plan_path) as handle:
            plan = json.load(handle)
    for case in cases:
        planned = set(plan.get(case, {}).get("seeds", [])) | set(seeds)
        plan[case] = {"seeds": sorted(planned), "scale": args.scale,
                      "seed_rule": "first_seed + %d i" % SEED_STRIDE}
    write_json_atomically(plan_path, plan)

    # Seed by seed across the cases, so an interrupted run leaves every case with seeds.
    todo = [(case, s) for s in seeds for case in cases if not is_complete(args.out, case, s)]

    def stop(signum, _frame):
        raise Interrupted(signal.Signals(signum).name)

    signal.signal(signal.SIGTERM, stop)
    measured = {case: [] for case in cases}
    start = time.monotonic()
    try:
        for k, (case, seed) in enumerate(todo):
            run = run_seed(verify, args.out, case, seed, args.threads, args.scale, args.prune)
            measured[case].append(run["wall_time_s"])
            for c in cases:
                if measured[c]:
                    speed[c] = sum(measured[c]) / len(measured[c])
            left = sum(speed[c] for c, _ in todo[k + 1:])
            verdict = {0: "passed", 1: "FAILED", 3: "INTERNAL ERROR"}[run["exit_code"]]
            eta = datetime.datetime.now() + datetime.timedelta(seconds=left)
            log("%s seed %d (%d/%d): %s in %.1f s; elapsed %s, ETA %s (%s)" % (
                case, seed, k + 1, len(todo), verdict, run["wall_time_s"],
                hms(time.monotonic() - start), hms(left), eta.strftime("%H:%M")))
    except (KeyboardInterrupt, Interrupted) as why:
        log("interrupted (%s): complete seeds are kept; rerun the same command to resume" %
            (why or "SIGINT"))
        return 130
    log("done: %d seeds in %s" % (len(todo), hms(time.monotonic() - start)))
    if args.markdown or args.json:
        return command_summarize(args.out, args.markdown, args.json, args.fail_on_violations)
    return 0


def describe_seeds(seeds):
    if len(seeds) <= 4:
        return ", ".join(str(s) for s in seeds)
    step = seeds[1] - seeds[0]
    if all(b - a == step for a, b in zip(seeds, seeds[1:])):
        return "%d, %d, ..., %d (%d seeds, step %d)" % (seeds[0], seeds[1], seeds[-1],
                                                         len(seeds), step)
    return ", ".join(str(s) for s in seeds)


# ---------------------------------------------------------------------------------------------
# Statistics (math only: no scipy needed)


def log_binomial_pmf(k, n, p):
    if p <= 0.0:
        return 0.0 if k == 0 else -math.inf
    if p >= 1.0:
        return 0.0 if k == n else -math.inf
    return (math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) +
            k * math.log(p) + (n - k) * math.log1p(-p))


def binomial_sf(k, n, p):
    """P(X >= k) for X ~ Binomial(n, p)."""
    if k <= 0:
        return 1.0
    return min(1.0, sum(math.exp(log_binomial_pmf(j, n, p)) for j in range(k, n + 1)))


def binomial_cdf(k, n, p):
    """P(X <= k)."""
    if k >= n:
        return 1.0
    return min(1.0, sum(math.exp(log_binomial_pmf(j, n, p)) for j in range(0, k + 1)))


def _bisect(f, lo, hi):
    """Root of an increasing f on [lo, hi]."""
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) < 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15 * max(1e-300, hi):
            break
    return 0.5 * (lo + hi)


def clopper_pearson(k, n, confidence=0.95):
    """Exact two-sided binomial interval for k successes in n trials."""
    alpha = 1.0 - confidence
    lower = 0.0 if k == 0 else _bisect(lambda p: binomial_sf(k, n, p) - alpha / 2, 0.0, 1.0)
    upper = 1.0 if k == n else _bisect(lambda p: alpha / 2 - binomial_cdf(k, n, p), 0.0, 1.0)
    return lower, upper


def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny, c, d = 1e-300, 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        for num in (m * (b - m) * x / ((a + m2 - 1) * (a + m2)),
                    -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1))):
            d = 1.0 + num * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + num / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-16:
            break
    return h


def regularized_beta(a, b, x):
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) +
                     b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_sf(t, dof):
    """P(T > t) for Student t with dof degrees of freedom (dof = None: standard normal)."""
    if dof is None:
        return 0.5 * math.erfc(t / math.sqrt(2.0))
    tail = 0.5 * regularized_beta(0.5 * dof, 0.5, dof / (dof + t * t))
    return tail if t >= 0 else 1.0 - tail


def identify_design(threshold, scores, max_dof=2000):
    """The (dof, per-check rate) for which threshold = z_threshold(rate, scores, dof) with
    rate = 1e-3 / k for an integer k <= 100 (how every case splits its budget), or None."""
    best = None
    for dof in [None] + list(range(1, max_dof + 1)):
        rate = 2.0 * scores * t_sf(threshold, dof)
        if rate <= 0.0:
            continue
        k = CASE_FALSE_FAILURE_RATE / rate
        if 1 <= round(k) <= 100 and abs(k - round(k)) < 1e-6 * k:
            best = (dof, rate)
            break
    return best


def fitted_tail(mean, sd, threshold, dof):
    """P(|X| > threshold) for X = mean + s T_dof, s such that X has standard deviation sd."""
    scale = sd / math.sqrt(dof / (dof - 2.0)) if dof is not None and dof > 2 else sd
    return (t_sf((threshold - mean) / scale, dof) + t_sf((threshold + mean) / scale, dof))


def sample_stats(values):
    """Mean, its standard error, sd, and the sd's standard error (from the sample kurtosis,
    so heavy tails widen it)."""
    n = len(values)
    if n < 2:
        return {"n": n, "mean": values[0] if n else None, "mean_se": None, "sd": None,
                "sd_se": None}
    mean = sum(values) / n
    m2 = sum((v - mean) ** 2 for v in values) / n
    m4 = sum((v - mean) ** 4 for v in values) / n
    var = m2 * n / (n - 1)
    sd = math.sqrt(var)
    var_of_var = max(m4 - (n - 3.0) / (n - 1.0) * var * var, 0.0) / n
    sd_se = math.sqrt(var_of_var) / (2.0 * sd) if sd > 0 else None
    return {"n": n, "mean": mean, "mean_se": sd / math.sqrt(n), "sd": sd, "sd_se": sd_se}


# ---------------------------------------------------------------------------------------------
# Summarizing


def read_checks_tsv(path):
    with open(path) as handle:
        lines = [line.rstrip("\n") for line in handle if not line.startswith("#")]
    header = lines[0].split("\t")
    rows = []
    for line in lines[1:]:
        if line.strip():
            rows.append(dict(zip(header, (float(v) for v in line.split("\t")))))
    return rows


def load_case(directory):
    """Every complete seed of one case folder: (run.json, summary.json, checks rows)."""
    seeds = []
    for name in sorted(os.listdir(directory)):
        path = os.path.join(directory, name)
        if not (re.fullmatch(r"seed_\d+", name) and os.path.isfile(os.path.join(path, "run.json"))):
            continue
        with open(os.path.join(path, "run.json")) as handle:
            run = json.load(handle)
        summary, rows = None, None
        if run["exit_code"] in (0, 1):
            with open(os.path.join(path, "summary.json")) as handle:
                summary = json.load(handle)
            rows = read_checks_tsv(os.path.join(path, "checks.tsv"))
            if len(rows) != len(summary["checks"]):
                raise ValueError("%s: checks.tsv and summary.json disagree" % path)
            # summary.json has full precision; a NaN or infinity is null there, kept from the tsv
            for row, check in zip(rows, summary["checks"]):
                for key in ("measured", "error", "expected", "systematic", "z", "threshold"):
                    if isinstance(check.get(key), (int, float)):
                        row[key] = float(check[key])
        seeds.append((run, summary, rows))
    seeds.sort(key=lambda s: s[0]["seed"])
    return seeds


WORST_OF = re.compile(r"worst of (\d+) z-scores")


def summarize_check(name, entries):
    """entries: one (seed, summary check, checks.tsv row) per seed that has the check."""
    power = bool(entries[0][1]["power"])
    n = len(entries)
    failures = sum(1 for _, _, row in entries if row["passed"] != 1.0)
    scores = []
    for _, check, _ in entries:
        match = WORST_OF.search(check.get("note", ""))
        scores.append(int(match.group(1)) if match else 1)
    worst_of = any(s > 1 for s in scores)
    # Design: the threshold of each seed (scores can differ between seeds) decoded into dof and
    # rate; the check's design rate is their mean.
    designs = [identify_design(row["threshold"], s) for (_, _, row), s in zip(entries, scores)]
    identified = all(d is not None for d in designs)
    dofs = sorted({d[0] for d in designs if d is not None}, key=lambda v: -1 if v is None else v)
    if identified:
        rates = [d[1] for d in designs]
        dof = dofs[0] if len(dofs) == 1 else None
        method = ("normal" if dofs == [None] else
                  "Student t, dof %s" % "/".join(str(v) for v in dofs))
    else:  # fall back to the normal tail
        rates = [2.0 * s * t_sf(row["threshold"], None) for (_, _, row), s in zip(entries, scores)]
        dof = None
        method = "normal (dof not identified)"
    if worst_of:
        method += ", Bonferroni over %s scores" % describe_range(scores)
    design = sum(rates) / n
    lo, hi = clopper_pearson(failures, n)
    pulls = [(row["measured"] - row["expected"]) / row["error"]
             for _, _, row in entries
             if row["error"] > 0 and all(math.isfinite(row[c]) for c in
                                         ("measured", "expected", "error"))]
    stats = sample_stats(pulls)
    sd_expected = math.sqrt(dof / (dof - 2.0)) if dof is not None and dof > 2 else 1.0
    systematic = [row["systematic"] / row["error"] for _, _, row in entries
                  if row["error"] > 0 and math.isfinite(row["systematic"])]
    result = {
        "name": name, "power": power, "seeds": n, "scores": describe_range(scores),
        "worst_of": worst_of, "design_method": method, "design_rate": design,
        "dof": dof if identified else None,
        "failures": failures, "failure_rate": failures / n, "failure_ci95": [lo, hi],
        "pull_n": stats["n"], "pull_mean": stats["mean"], "pull_mean_se": stats["mean_se"],
        "pull_sd": stats["sd"], "pull_sd_se": stats["sd_se"], "pull_sd_expected": sd_expected,
        # An exact check (a yes/no comparison: error 0 on every seed) has no pulls to miss.
        "exact": all(row["error"] == 0 for _, _, row in entries),
        "nonfinite": 0 if all(row["error"] == 0 for _, _, row in entries) else n - len(pulls),
        "systematic": any(v > 0 for v in systematic),
        "systematic_over_error": (sorted(systematic)[len(systematic) // 2] if systematic
                                  else None),
        "threshold_max": max(row["threshold"] for _, _, row in entries),
        "violations": [], "flags": [],
    }
    # Rate of |z| > threshold extrapolated from the seeds' z: z = mu + s T_dof with mu and s fitted
    # (s from the sd of z over that of a t_dof); the design rate when mu = 0 and s = 1. For a
    # power check one minus it: the chance of not firing. A rough figure, not a measurement,
    # and none for the extreme of many scores (not t-distributed) of an ordinary check.
    finite_z = [(row["z"], seed) for seed, _, row in entries if math.isfinite(row["z"])]
    zstats = sample_stats([z for z, _ in finite_z])
    result["z_mean"], result["z_sd"] = zstats["mean"], zstats["sd"]
    result["tail_rate_fit"] = None
    if zstats["sd"] and (power or not worst_of):
        threshold = sum(row["threshold"] for _, _, row in entries) / n
        tail = fitted_tail(zstats["mean"], zstats["sd"], threshold, dof)
        result["tail_rate_fit"] = 1.0 - tail if power else tail
    if power:
        result["min_abs_z"] = min(abs(z) for z, _ in finite_z) if finite_z else None
        result["min_abs_z_seed"] = (min(finite_z, key=lambda v: abs(v[0]))[1] if finite_z
                                    else None)
        result["threshold_plus_3"] = result["threshold_max"] + 3.0
        zs = [abs(z) for z, _ in finite_z]
        if failures:
            result["violations"].append("did not fire in %d of %d seeds" % (failures, n))
        elif zs and min(zs) < result["threshold_plus_3"]:
            result["flags"].append("thin power margin: min abs z %.2f < threshold + 3 = %.2f" %
                                   (min(zs), result["threshold_plus_3"]))
    else:
        p = binomial_sf(failures, n, design)
        result["binomial_p"] = p
        if failures and p < FLAG_P:
            result["violations"].append(
                "fails more often than designed: %d of %d, design %.2g, binomial p = %.2g" %
                (failures, n, design, p))
    if worst_of:
        # The signed extreme of many scores is not N(0, 1): instead, the probability that the
        # worst of independent t_dof scores is at least as large, uniform on (0, 1) if the scores
        # are independent (correlated scores push it up: conservative).
        u = []
        for (_, _, row), s in zip(entries, scores):
            x = abs(row["measured"])
            if math.isfinite(x):
                u.append(-math.expm1(s * math.log1p(-min(2.0 * t_sf(x, dof), 1.0 - 1e-16))))
        ustats = sample_stats(u)
        result["worst_p_mean"] = ustats["mean"]
        result["worst_p_mean_se"] = ustats["mean_se"]
        if (not power and ustats["mean_se"] and
                0.5 - ustats["mean"] > FLAG_SIGMAS * ustats["mean_se"]):
            result["flags"].append("worst scores larger than for independent t scores: "
                                   "mean p %.3f +- %.3f < 0.5" % (ustats["mean"],
                                                                  ustats["mean_se"]))
    elif stats["mean_se"]:
        if not power and abs(stats["mean"]) > FLAG_SIGMAS * stats["mean_se"]:
            allowance = result["systematic_over_error"] or 0.0
            covered = abs(stats["mean"]) <= allowance + FLAG_SIGMAS * stats["mean_se"]
            result["flags"].append("mean pull %.3f +- %.3f away from 0 (%s)" % (
                stats["mean"], stats["mean_se"],
                ("systematic allowance %.2f error: %s, excess %.2f +- %.2f" % (
                    allowance, "within 3 standard errors" if covered else "beyond it",
                    abs(stats["mean"]) - allowance, stats["mean_se"])) if allowance else
                "no systematic allowance"))
        if (not power and stats["sd_se"] and
                abs(stats["sd"] - sd_expected) > FLAG_SIGMAS * stats["sd_se"]):
            result["flags"].append("pull sd %.3f +- %.3f, expected %.3f (%s)" % (
                stats["sd"], stats["sd_se"], sd_expected,
                "errors underestimated" if stats["sd"] > sd_expected else
                "errors overestimated"))
    if result["nonfinite"]:
        result["flags"].append("%d seeds with a non-finite value" % result["nonfinite"])
    result["flags"] = result["violations"] + result["flags"]
    return result


def describe_range(values):
    lo, hi = min(values), max(values)
    return str(lo) if lo == hi else "%d-%d" % (lo, hi)


def summarize_case(case, seeds):
    names = []
    by_name = {}
    crashed = [run["seed"] for run, summary, _ in seeds if summary is None]
    versions = sorted({summary["version"] for _, summary, _ in seeds if summary})
    for run, summary, rows in seeds:
        if summary is None:
            continue
        for check, row in zip(summary["checks"], rows):
            name = check["quantity"]
            if name not in by_name:
                by_name[name] = []
                names.append(name)
            by_name[name].append((run["seed"], check, row))
    checks = [summarize_check(name, by_name[name]) for name in names]
    n = len(seeds)
    case_failures = sum(1 for run, summary, rows in seeds
                        if summary is None or any(r["passed"] != 1.0 and r["power"] == 0.0
                                                  for r in rows))
    no_power = sum(1 for run, summary, rows in seeds
                   if summary is not None and any(r["passed"] != 1.0 and r["power"] == 1.0
                                                  for r in rows))
    design = sum(c["design_rate"] for c in checks if not c["power"])
    lo, hi = clopper_pearson(case_failures, n)
    p = binomial_sf(case_failures, n, design)
    walls = [run["wall_time_s"] for run, _, _ in seeds]
    result = {
        "case": case, "seeds": [run["seed"] for run, _, _ in seeds], "seed_count": n,
        "versions": versions, "scale": sorted({run["scale"] for run, _, _ in seeds}),
        "threads": sorted({run["threads"] for run, _, _ in seeds}),
        "wall_time_total_s": sum(walls), "wall_time_mean_s": sum(walls) / n,
        "internal_errors": crashed,
        "false_failures": case_failures, "false_failure_ci95": [lo, hi],
        "design_rate": design, "binomial_p": p,
        "seeds_with_a_power_check_not_firing": no_power,
        "checks": checks, "violations": [],
    }
    if crashed:
        result["violations"].append("internal error (exit 3) at seeds %s" %
                                    ", ".join(str(s) for s in crashed))
    if case_failures and p < FLAG_P:
        result["violations"].append("the case fails more often than designed: %d of %d, design "
                                    "%.2g, binomial p = %.2g" % (case_failures, n, design, p))
    result["flags"] = list(result["violations"])
    return result


def summarize(directory):
    cases_known = None
    if os.path.exists(os.path.join(directory, "cases.json")):
        with open(os.path.join(directory, "cases.json")) as handle:
            cases_known = json.load(handle)["cases"]
    present = sorted(d for d in os.listdir(directory)
                     if os.path.isdir(os.path.join(directory, d)) and not d.startswith("."))
    cases = []
    for case in (cases_known or []) + [c for c in present if c not in (cases_known or [])]:
        if case in present:
            seeds = load_case(os.path.join(directory, case))
            if seeds:
                cases.append(summarize_case(case, seeds))
    calibrated = [c["case"] for c in cases]
    return {
        "flag_rules": {
            "binomial_p_below": FLAG_P, "sigmas": FLAG_SIGMAS,
            "power_margin": "min abs z < threshold + 3",
        },
        "case_false_failure_rate": CASE_FALSE_FAILURE_RATE,
        "cases": cases,
        "calibrated": calibrated,
        "not_calibrated": [c for c in (cases_known or []) if c not in calibrated],
    }


def fmt(value, digits=3):
    if value is None:
        return "-"
    if isinstance(value, float) and (abs(value) >= 1e4 or (value != 0 and abs(value) < 1e-2)):
        return "%.*g" % (digits, value)
    return "%.*f" % (digits, value)


def markdown(summary):
    out = ["# Calibration of the verify cases", ""]
    out += [
        "How often each check of `verify` fails over many seeds, against the false-failure "
        "rate its threshold was designed for (each case: 1e-3 in total, Bonferroni over its "
        "checks). Made by `verification/calibrate.py`; the numbers are in `calibration.json`.",
        "",
        "**Calibrated:** %s." % (", ".join("`%s` (%d seeds)" % (c["case"], c["seed_count"])
                                          for c in summary["cases"]) or "none"),
        "**Not calibrated yet:** %s." % (", ".join("`%s`" % c for c in summary["not_calibrated"])
                                         or "none"),
        "",
        "The kept results of every seed (`run.json`, `summary.json`, `checks.tsv`) are in "
        "`verification/calibration/CASE/seed_S/`. To rerun or extend them (seeds already "
        "present are skipped, so a larger `--seeds` adds seeds; `--cases all` calibrates every "
        "case; the harness prints the planned cost before it starts):",
        "",
        "```sh",
        "/usr/bin/python3 verification/calibrate.py --verify build/release/verification/verify \\",
        "    --cases %s --seeds %d --threads 2 --prune --out verification/calibration \\" % (
            ",".join(c["case"] for c in summary["cases"]) or "all",
            max([c["seed_count"] for c in summary["cases"]] or [100])),
        "    --markdown verification/CALIBRATION.md --json verification/calibration.json",
        "```",
        "",
        "`--summarize verification/calibration` rewrites the summary alone. Without `--prune` "
        "each seed folder keeps verify's whole output, which "
        "`verification/calibrate_golden.py` needs to measure the golden tests over the same "
        "seeds (GOLDEN_CALIBRATION.md).",
        "",
        "## Method",
        "",
        "* Seeds first_seed + 100 i (i = 0 .. N-1): the cases key sub-ensembles by seed + k "
        "(k <= 11) and 2 seed (+1), so consecutive seeds would share random keys.",
        "* Failures: an ordinary check that did not pass; a power check that did not fire (did "
        "not reject its wrong expectation). 95% intervals: Clopper-Pearson. With no failure in "
        "N seeds the upper bound is about 3.7 / N: a rate of 1e-3 per case is beyond direct "
        "measurement at hundreds of seeds, so the counts catch gross miscalibration and the "
        "pulls and fitted rates carry the rest.",
        "* Design rate: the two-sided tail at the check's threshold, 2 Q(T) per score, times "
        "the number of scores for a worst-of-n check (Bonferroni). The degrees of freedom are "
        "decoded from the threshold (the dof at which the rate is 1e-3 / k for an integer k, "
        "as the cases split their budget); the column says which tail was used.",
        "* Flags: an ordinary check whose failures have one-sided binomial p < %g at its "
        "design rate; a power check that did not fire in every seed, or whose smallest |z| is "
        "below threshold + 3; a mean pull more than %g standard errors from 0, a pull sd more "
        "than %g standard errors from its expectation (sqrt(dof/(dof-2)) for a Student-t "
        "error)." % (summary["flag_rules"]["binomial_p_below"], summary["flag_rules"]["sigmas"],
                     summary["flag_rules"]["sigmas"]),
        "* Power margin: the smallest |z| over the seeds against threshold + 3.",
        "* Fitted rate: the rate of failing (a power check: of not firing) extrapolated from the "
        "seeds' z, fitted as z = mu + s t_dof (mean and sd of z over the seeds); with mu = 0, "
        "s = 1 it is the design rate. A rough figure where no seed fails, not a measurement; "
        "none for an ordinary worst-of-n check.",
        "* Pull = (measured - expected) / error per seed. A check with a systematic allowance "
        "(added in quadrature to the error in its z) may have a mean pull up to "
        "systematic / error. For a worst-of-n check the pull is the signed extreme of its n "
        "scores, not N(0, 1): instead p_worst = 1 - (1 - 2 Q(|worst|))^n, uniform with mean "
        "0.5 for independent scores (above 0.5 for correlated ones, which is conservative).",
        "",
    ]
    for case in summary["cases"]:
        out += ["## `%s`" % case["case"], ""]
        out += [
            "verify version %s, %s scale, --threads %s; %d seeds: %s; wall time %s "
            "(%.1f s per seed, as timed by the harness: it includes the machine's load)." % (", ".join(case["versions"]), "/".join(case["scale"]),
                                    "/".join(str(t) for t in case["threads"]),
                                    case["seed_count"], describe_seeds(case["seeds"]),
                                    hms(case["wall_time_total_s"]),
                                    case["wall_time_mean_s"]),
            "",
            "Seeds with an ordinary check failing or an internal error: %d of %d (95%%: %s-%s), design %s "
            "(binomial p = %s). Seeds with a power check not firing: %d.%s" % (
                case["false_failures"], case["seed_count"], fmt(case["false_failure_ci95"][0]),
                fmt(case["false_failure_ci95"][1]), fmt(case["design_rate"]),
                fmt(case["binomial_p"]), case["seeds_with_a_power_check_not_firing"],
                " Internal errors at seeds %s." % ", ".join(str(s) for s in case["internal_errors"])
                if case["internal_errors"] else ""),
            "",
            "| check | kind | failures / seeds | 95% interval | design rate (tail) | "
            "fitted rate | pull mean | pull sd (expected) | systematic | "
            "power: min abs z (seed) / threshold + 3 | flags |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for c in case["checks"]:
            kind = "power" if c["power"] else "ordinary"
            if c["worst_of"]:
                kind += ", worst of %s" % c["scores"]
                pull_mean = "%s (p_worst mean %s +- %s)" % (
                    fmt(c["pull_mean"]), fmt(c.get("worst_p_mean")), fmt(c.get("worst_p_mean_se")))
                pull_sd = fmt(c["pull_sd"])
            else:
                pull_mean = "%s +- %s" % (fmt(c["pull_mean"]), fmt(c["pull_mean_se"]))
                pull_sd = "%s +- %s (%s)" % (fmt(c["pull_sd"]), fmt(c["pull_sd_se"]),
                                             fmt(c["pull_sd_expected"]))
            systematic = ("yes (%s error)" % fmt(c["systematic_over_error"]) if c["systematic"]
                          else "no")
            margin = ("%s (seed %s) / %s" % (fmt(c["min_abs_z"]), c["min_abs_z_seed"],
                                             fmt(c["threshold_plus_3"])) if c["power"] else "")
            design = "%s (%s)" % (fmt(c["design_rate"]), c["design_method"])
            if c["power"]:
                design = "(%s)" % c["design_method"]
            flags = "; ".join(mark(f, c).replace("|", "\\|") for f in c["flags"])
            out.append("| %s | %s | %d / %d | %s-%s | %s | %s | %s | %s | %s | %s | %s |" % (
                c["name"].replace("|", "\\|"), kind, c["failures"], c["seeds"],
                fmt(c["failure_ci95"][0]), fmt(c["failure_ci95"][1]), design,
                fmt(c["tail_rate_fit"], 2), pull_mean,
                pull_sd, systematic, margin, flags))
        out.append("")
        if case["flags"]:
            out += ["Case flags: " + "; ".join(mark(f, case) for f in case["flags"]), ""]
    flagged = [(case["case"], c["name"], mark(f, c)) for case in summary["cases"]
               for c in case["checks"] for f in c["flags"]]
    flagged += [(case["case"], "the case", mark(f, case)) for case in summary["cases"]
                for f in case["flags"]]
    out += ["## Flagged", "",
            "VIOLATION: the design does not hold (more failures than designed, a power check "
            "that did not fire, an internal error). The other flags are warnings (pulls, power "
            "margin): at 3 standard errors, about 1 check in 200 is flagged by chance.", ""]
    if flagged:
        out += ["* `%s`, %s: %s" % f for f in flagged]
    else:
        out.append("Nothing: every check within its design at these seeds.")
    out.append("")
    return "\n".join(out)


def mark(flag, item):
    return ("**VIOLATION: %s**" if flag in item["violations"] else "%s") % flag


def count(summary, key):
    return sum(len(c[key]) for case in summary["cases"] for c in case["checks"]) + sum(
        len(case[key]) for case in summary["cases"])


def command_summarize(directory, markdown_path, json_path, fail_on_violations):
    summary = summarize(directory)
    if not summary["cases"]:
        log("no complete seed in %s" % directory)
        return 2
    if json_path:
        write_json_atomically(json_path, summary)
    if markdown_path:
        tmp = markdown_path + ".tmp"
        with open(tmp, "w") as handle:
            handle.write(markdown(summary))
        os.replace(tmp, markdown_path)
    flags, violations = count(summary, "flags"), count(summary, "violations")
    for case in summary["cases"]:
        log("%s: %d seeds, %d with an ordinary check failing, %d with a power check not firing"
            % (case["case"], case["seed_count"], case["false_failures"],
               case["seeds_with_a_power_check_not_firing"]))
    log("%d flags, %d of them violations of the design" % (flags, violations))
    return 1 if (fail_on_violations and violations) else 0


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--verify", help="path of the verify program")
    parser.add_argument("--cases", default="all", help="all or NAME[,NAME]")
    parser.add_argument("--seeds", type=int, help="number of seeds per case")
    parser.add_argument("--first-seed", type=int, default=1)
    parser.add_argument("--out", help="calibration folder (one subfolder per case and seed)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--scale", default="quick", choices=["quick", "full"])
    parser.add_argument("--prune", action="store_true",
                        help="keep only run.json, summary.json and checks.tsv of each seed")
    parser.add_argument("--dry-run", action="store_true", help="print the planned cost, run nothing")
    parser.add_argument("--summarize", metavar="DIR", help="summarize DIR, run nothing")
    parser.add_argument("--markdown", help="write the summary as Markdown here")
    parser.add_argument("--json", help="write the summary as JSON here")
    parser.add_argument("--fail-on-violations", action="store_true",
                        help="exit 1 when a check violates its design (more failures than "
                        "designed, a power check not firing, an internal error)")
    args = parser.parse_args(argv)
    if args.summarize:
        if not (args.markdown or args.json):
            parser.error("--summarize needs --markdown and/or --json")
        return command_summarize(args.summarize, args.markdown, args.json,
                                 args.fail_on_violations)
    if not (args.verify and args.seeds and args.out):
        parser.error("a run needs --verify, --seeds and --out (or --summarize DIR)")
    if args.threads < 1:
        parser.error("--threads must be >= 1")
    try:
        return command_run(args)
    except (RuntimeError, subprocess.CalledProcessError) as error:
        log("error: %s" % error)
        return 2


if __name__ == "__main__":
    sys.exit(main())
