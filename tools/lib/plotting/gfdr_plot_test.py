#!/usr/bin/python3
"""Known-answer checks of gfdr_plot's helpers, and verify's plot_case.py on synthetic folders
and on each case's golden data (the column names it depends on).

Usage: /usr/bin/python3 tools/lib/plotting/gfdr_plot_test.py   (exit 0: all passed)
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, HERE)

import gfdr_plot  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PLOT_CASE = os.path.join(ROOT, "verification", "plot_case.py")
# The columns verification/cases/r1_equilibrium.cpp writes to fdr.tsv.
FDR_COLUMNS = ["omega", "omega_hat", "lhs_T0", "lhs_error", "fdr_window_T0",
               "fdr_window_T0_error", "chi2_imag", "chi2_imag_error", "z_score", "chi2_imag_plus",
               "chi2_imag_plus_error", "chi2_imag_minus", "chi2_imag_minus_error", "S", "S_error"]


def write(path, text):
    with open(path, "w") as handle:
        handle.write(text)


def plot_case(directory):
    """Runs plot_case.py from the source tree; returns the completed process."""
    return subprocess.run([sys.executable, PLOT_CASE, directory], capture_output=True,
                          text=True, timeout=120)


class ReadTable(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.folder)

    def test_comments_header_units_and_nan(self):
        path = os.path.join(self.folder, "t.tsv")
        write(path, "# a comment\nomega[1/tau]\tS\tS_error\n0.5\t2\tnan\n\n# late comment\n"
                    "1.5\t-3e-2\t0.25\n")
        table = gfdr_plot.read_table(path)
        self.assertEqual(list(table), ["omega", "S", "S_error"])
        np.testing.assert_array_equal(table["omega"], [0.5, 1.5])
        np.testing.assert_array_equal(table["S"], [2.0, -0.03])
        self.assertTrue(math.isnan(table["S_error"][0]))
        self.assertEqual(table["S_error"][1], 0.25)

    def test_header_only_gives_empty_columns(self):
        path = os.path.join(self.folder, "t.tsv")
        write(path, "# nothing measured\nx\ty\n")
        table = gfdr_plot.read_table(path)
        self.assertEqual(list(table), ["x", "y"])
        self.assertEqual(table["x"].size, 0)

    def test_absent_is_none(self):
        self.assertIsNone(gfdr_plot.read_table(os.path.join(self.folder, "none.tsv")))

    def test_ragged_row_is_an_error(self):
        path = os.path.join(self.folder, "t.tsv")
        write(path, "x\ty\n1\t2\n3\n")
        with self.assertRaisesRegex(ValueError, "t.tsv:3"):
            gfdr_plot.read_table(path)

    def test_summary(self):
        self.assertEqual(gfdr_plot.read_summary(self.folder), {})
        write(os.path.join(self.folder, "summary.json"), '{"case": "x"}')
        self.assertEqual(gfdr_plot.read_summary(self.folder), {"case": "x"})


class ErrorColumns(unittest.TestCase):
    TABLE = {"z": 0, "density_measured": 0, "density_error": 0, "S": 0, "S_err": 0,
             "kappa_plus": 0, "kappa_plus_error": 0, "alone": 0}

    def test_pairs(self):
        self.assertEqual(gfdr_plot.error_column(self.TABLE, "density_measured"), "density_error")
        self.assertEqual(gfdr_plot.error_column(self.TABLE, "S"), "S_err")
        self.assertEqual(gfdr_plot.error_column(self.TABLE, "kappa_plus"), "kappa_plus_error")
        self.assertIsNone(gfdr_plot.error_column(self.TABLE, "alone"))

    def test_is_error_column(self):
        self.assertTrue(gfdr_plot.is_error_column(self.TABLE, "density_error"))
        self.assertTrue(gfdr_plot.is_error_column(self.TABLE, "S_err"))
        self.assertFalse(gfdr_plot.is_error_column(self.TABLE, "kappa_plus"))
        self.assertFalse(gfdr_plot.is_error_column(self.TABLE, "alone"))


class Drawing(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.folder)

    def test_band_fills_plus_minus_error(self):
        fig, ax = plt.subplots()
        gfdr_plot.band(ax, [0, 1], [1.0, 2.0], [0.5, 0.25], "C0", "y")
        vertices = ax.collections[0].get_paths()[0].vertices
        self.assertAlmostEqual(vertices[:, 1].min(), 0.5)
        self.assertAlmostEqual(vertices[:, 1].max(), 2.25)
        np.testing.assert_array_equal(ax.lines[0].get_ydata(), [1.0, 2.0])
        plt.close(fig)

    def test_errorbar_or_line(self):
        fig, ax = plt.subplots()
        table = {"x": np.array([0.0, 1.0]), "a_measured": np.array([1.0, 2.0]),
                 "a_error": np.array([0.1, 0.1]), "b": np.array([3.0, 4.0])}
        gfdr_plot.errorbar_or_line(ax, table, "x", "a_measured")
        self.assertEqual(len(ax.containers), 1)  # an errorbar
        gfdr_plot.errorbar_or_line(ax, table, "x", "b")
        self.assertEqual(len(ax.containers), 1)
        np.testing.assert_array_equal(ax.lines[-1].get_ydata(), [3.0, 4.0])
        plt.close(fig)

    def test_fdr_panel_draws_both_sides_and_thresholds(self):
        fig, (main, zs) = gfdr_plot.fdr_figure()
        x = np.linspace(0.1, 10, 20)
        gfdr_plot.fdr_panel(main, zs, x, x, 0.1 + 0 * x, x, 0.2 + 0 * x, z=0 * x, threshold=3.0)
        self.assertEqual(len(main.collections), 2)
        levels = sorted(line.get_ydata()[0] for line in zs.lines if len(line.get_ydata()) == 2)
        self.assertEqual(levels, [-3.0, 0.0, 3.0])
        plt.close(fig)

    def test_save_writes_png_and_no_temporary(self):
        fig, ax = plt.subplots()
        ax.plot([0, 1], [0, 1])
        path = os.path.join(self.folder, "p.png")
        gfdr_plot.save(fig, path)
        with open(path, "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertEqual(os.listdir(self.folder), ["p.png"])


class PlotCase(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.mkdtemp()

    def tearDown(self):
        shutil.rmtree(self.folder)

    def assert_plot(self, directory):
        result = plot_case(directory)
        self.assertEqual(result.returncode, 0, result.stderr)
        path = os.path.join(directory, "plot.png")
        self.assertTrue(os.path.exists(path), result.stderr)
        self.assertGreater(os.path.getsize(path), 1000)

    def test_synthetic_r1_equilibrium(self):
        write(os.path.join(self.folder, "summary.json"), json.dumps({"case": "r1_equilibrium"}))
        rows = []
        for k in range(12):
            w_hat = 0.35 + k
            value = 1.0 / (1.0 + (w_hat - 1.5) ** 2)
            row = {name: 0.05 for name in FDR_COLUMNS}
            row.update(omega=w_hat / 28.0, omega_hat=w_hat, lhs_T0=value, fdr_window_T0=value,
                       chi2_imag=value * 1.02, z_score=0.1 * k - 0.5, S=10 * value)
            rows.append("\t".join(repr(row[name]) for name in FDR_COLUMNS))
        write(os.path.join(self.folder, "fdr.tsv"),
              "# synthetic\n" + "\t".join(FDR_COLUMNS) + "\n" + "\n".join(rows) + "\n")
        self.assert_plot(self.folder)

    def test_unknown_case_plots_every_table(self):
        write(os.path.join(self.folder, "summary.json"), json.dumps({"case": "no_such_case"}))
        write(os.path.join(self.folder, "profile.tsv"),
              "# t\nz\tn_measured\tn_error\tn_model\n1\t2\t0.1\t2.1\n2\t1\t0.1\t0.9\n")
        write(os.path.join(self.folder, "checks.tsv"), "measured\terror\n1\t0.1\n")
        self.assert_plot(self.folder)

    def test_every_case_on_its_golden_data(self):
        golden = os.path.join(ROOT, "golden_data")
        cases = ["boltzmann_profile", "equipartition_r1", "r1_equilibrium",
                 "scaling_collapse_g", "stability", "steady_state_balance"]
        for case in cases:
            source = os.path.join(golden, case)
            if not os.path.isdir(source):
                continue
            with self.subTest(case=case):
                directory = os.path.join(self.folder, case)
                shutil.copytree(source, directory)
                with open(os.path.join(directory, "summary.json")) as handle:
                    self.assertEqual(json.load(handle)["case"], case)
                self.assert_plot(directory)


if __name__ == "__main__":
    unittest.main()
