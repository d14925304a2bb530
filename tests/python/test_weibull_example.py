"""examples/python/weibull_ct.py, the Weibull Monte Carlo of the compact tension test, as a test.

Run by CTest (labels "python" and "examples") with PYTHONPATH at build/python and
LSMA_SOURCE_DIR the repository. The script is run as its header says, with 8 seeds, and its
outputs are checked: a PNG figure, at least 8 distinct seeds, a different break log for each
seed (a Monte Carlo whose samples are equal is no Monte Carlo), and what the strength field
may and may not change: it scales the critical strains only, so every run is the uniform run
until its first break, the springs break when their strain passes their own threshold, and
the peak force and the crack differ from seed to seed but stay near the uniform run's.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SRC = os.environ["LSMA_SOURCE_DIR"]
SCRIPT = os.path.join(SRC, "examples", "python", "weibull_ct.py")
EPS_T = "0.000116"  # critical_strain of examples/compact_tension/ct.toml, as %.9g prints it
NOTCH_TIP = (0.1, 0.136)  # examples/compact_tension/ct.geo


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def least_squares_deviation(rows):
    """The script's documented rule, written out again: the slope s of x - x_tip on the depth
    y_tip - y over the break log's rows with y < y_tip, by the normal equations; atan(s)."""
    pts = [(NOTCH_TIP[1] - float(r["y"]), float(r["x"]) - NOTCH_TIP[0]) for r in rows
           if float(r["y"]) < NOTCH_TIP[1]]
    n = len(pts)
    md = sum(p[0] for p in pts) / n
    mo = sum(p[1] for p in pts) / n
    s = sum((d - md) * (o - mo) for d, o in pts) / sum((d - md) ** 2 for d, _ in pts)
    return math.degrees(math.atan(s)), n


class WeibullExampleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="lsma_weibull_")
        cls.out = os.path.join(cls.tmp.name, "weibull_ct")
        r = subprocess.run([sys.executable, SCRIPT, "--seeds", "8", "--out", cls.out],
                           cwd=SRC, capture_output=True, text=True)
        if r.returncode != 0:
            raise AssertionError(f"weibull_ct.py failed ({r.returncode}):\n{r.stderr}")
        cls.stdout = r.stdout
        with open(os.path.join(cls.out, "results.json")) as f:
            cls.res = json.load(f)
        cls.uniform = cls.res["uniform"]
        cls.mc = [r for r in cls.res["runs"] if r["weibull_modulus"] > 0]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def breaks(self, run):
        return read_csv(os.path.join(self.out, run["run_dir"], "breaks.csv"))

    def series(self, run):
        with open(os.path.join(self.out, run["run_dir"], "timeseries.csv")) as f:
            return f.read().splitlines()

    def test_outputs(self):
        with open(os.path.join(self.out, "weibull_ct.png"), "rb") as f:
            png = f.read()
        self.assertEqual(png[:8], b"\x89PNG\r\n\x1a\n")
        self.assertGreater(len(png), 10000)  # a drawn figure, not an empty canvas
        seeds = [r["seed"] for r in self.mc]
        self.assertGreaterEqual(len(set(seeds)), 8)
        self.assertEqual(self.uniform["weibull_modulus"], 0)
        # results.csv: the same rows as results.json, uniform first.
        rows = read_csv(os.path.join(self.out, "results.csv"))
        self.assertEqual([r["seed"] for r in rows], ["uniform"] + [str(s) for s in seeds])
        for row, run in zip(rows, self.res["runs"]):
            self.assertEqual(float(row["peak_force_N"]), run["peak_force_N"])
        self.assertIn("Weibull m = 8, 8 seeds: peak force", self.stdout)

    def test_each_seed_its_own_break_log(self):
        logs = {}
        for run in [self.uniform] + self.mc:
            logs[str(run["seed"])] = tuple((r["step"], r["spring"]) for r in self.breaks(run))
        names = list(logs)
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                self.assertTrue(logs[a] != logs[b], f"seeds {a} and {b}: the same breaks")

    def test_the_field_scales_the_thresholds_only(self):
        uni = self.series(self.uniform)
        for run in [self.uniform] + self.mc:
            rows = self.breaks(run)
            self.assertGreater(len(rows), 0)
            for r in rows:
                # A spring breaks (mode normal) when its normal strain passes its threshold.
                if r["mode"] == "normal":
                    self.assertGreaterEqual(float(r["strain"]), float(r["threshold"]), r)
            thresholds = {r["threshold"] for r in rows if r["mode"] != "released"}
            if run is self.uniform:
                self.assertEqual(thresholds, {EPS_T})
                continue
            self.assertGreater(len(thresholds), 1, run["seed"])  # each spring its own
            # The same stiffness and mass: until a spring breaks, the run is the uniform one,
            # row for row of the time series.
            first = min(float(self.breaks(self.uniform)[0]["time"]), float(rows[0]["time"]))
            mine = self.series(run)
            self.assertEqual(mine[0], uni[0])
            same = [k for k in range(1, min(len(mine), len(uni)))
                    if float(mine[k].split(",")[0]) < first]
            self.assertGreater(len(same), 10)
            for k in same:
                self.assertEqual(mine[k], uni[k], (run["seed"], k))

    def test_peak_force_and_deviation(self):
        f0 = self.uniform["peak_force_N"]
        self.assertGreater(f0, 0)  # the drive pulls the specimen open (+x)
        forces = [r["peak_force_N"] for r in self.mc]
        # The strength field has mean 1 and a coefficient of variation of 15 % (m = 8). The
        # peak force depends on the strengths of the springs the crack starts through, several
        # of them, not on one: a band of +-50 % of the uniform run's is more than three times
        # one spring's scatter.
        for r in self.mc:
            self.assertGreater(r["peak_force_N"], 0.5 * f0, r["seed"])
            self.assertLess(r["peak_force_N"], 1.5 * f0, r["seed"])
        self.assertGreater(max(forces) - min(forces), 0)
        devs = [r["deviation_deg"] for r in self.mc]
        self.assertGreater(max(devs) - min(devs), 0)
        for run in [self.uniform] + self.mc:
            # Every crack runs through the ligament to the bottom edge (the deck's stop rule).
            self.assertEqual(run["reason"], "stop rule crack_at_bottom")
            self.assertGreater(run["fracture_dissipation_J"], 0)
            # The deviation is the documented least-squares rule applied to the break log (the
            # script fits the doubles of sim.breaks, this the 9 digits of breaks.csv: 1e-10 m
            # in offsets of centimetres, some 1e-8 of the angle).
            d, n = least_squares_deviation(self.breaks(run))
            self.assertEqual(n, run["fitted_breaks"])
            self.assertAlmostEqual(d, run["deviation_deg"], delta=1e-6)
            # The mode I crack of 0.304 m/s (paper §6.4: straight): it runs down the
            # ligament, not sideways.
            self.assertLess(abs(run["deviation_deg"]), 30.0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
