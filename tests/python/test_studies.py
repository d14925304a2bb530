"""lsma.verify, lsma.studies and lsma.crack against the command-line program (docs/python.md).

Run by CTest (label "python") as test_lsma.py is: PYTHONPATH at build/python, LSMA_EXE the CLI,
LSMA_SOURCE_DIR the repository. The rows of a study equal the JSON `lsma verify NAME --out DIR`
writes, and the cantilever's deflections are checked against Euler-Bernoulli beam theory
(Wang et al. 2020 §6.1); crack(DIR) equals the crack.json of `lsma crack DIR`, and crack(sim)
the same analysis of the Simulation in memory. Only the cheap studies run (rotation ~0 s,
cantilever a few seconds); the CT run is the deck's fastest rate, stopped at the bottom.
"""
import json
import math
import os
import pathlib
import shutil
import subprocess
import tempfile
import unittest

import lsma

EXE = os.environ["LSMA_EXE"]
SRC = os.environ["LSMA_SOURCE_DIR"]
CANTILEVER = os.path.join(SRC, "examples", "cantilever", "cantilever.toml")
CT = os.path.join(SRC, "examples", "compact_tension", "ct.toml")
# The study's fastest sleeve (3.318 m/s, docs/fracture.md): the crack reaches the bottom
# (the deck's stop rule) within ~2000 steps. No frames.
CT_SET = ["motion.1.value=3.318", "analysis.end_time=2.3e-4", "output.vtu_interval=0"]


def cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


def read_json(path):
    with open(path) as f:
        return json.load(f)


class StudiesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="lsma_test_studies_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_studies_are_the_cli_list(self):
        names = [name for name, _ in lsma.studies()]
        self.assertEqual(len(names), len(set(names)))
        self.assertIn("cantilever", names)
        help_text = cli("verify", "--help").stdout
        for name, summary in lsma.studies():
            self.assertIn(f"  {name}: {summary}", help_text)

    def test_unknown_study_is_the_cli_message(self):
        r = cli("verify", "no-such-study", "--out", os.path.join(self.tmp, "unknown"))
        self.assertEqual(r.returncode, 2)
        with self.assertRaises(lsma.InputError) as e:
            lsma.verify("no-such-study")
        self.assertIsInstance(e.exception, ValueError)
        self.assertEqual(str(e.exception), r.stderr.strip())
        self.assertIn("unknown study \"no-such-study\" (studies: cantilever,", str(e.exception))

    def test_bad_threads_is_the_cli_message(self):
        r = cli("verify", "rotation", "--threads", "0", "--out", os.path.join(self.tmp, "t0"))
        self.assertEqual(r.returncode, 2)
        with self.assertRaises(lsma.InputError) as e:
            lsma.verify("rotation", threads=0)
        self.assertEqual(str(e.exception), r.stderr.strip())
        self.assertEqual(str(e.exception), "--threads: `0` is not an integer >= 1")
        with self.assertRaises(lsma.InputError):
            lsma.verify("rotation", threads="two")
        with self.assertRaises(lsma.InputError) as e:
            lsma.verify("rotation", out="")
        self.assertIn("out names no folder", str(e.exception))

    def test_rotation_tables_equal_the_cli_json(self):
        out = os.path.join(self.tmp, "rotation_cli")
        r = cli("verify", "rotation", "--out", out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        written = read_json(os.path.join(out, "rotation.json"))
        tables = lsma.verify("rotation", threads=2)  # no files: two tables, a dict of lists
        self.assertEqual(set(tables), {"intact", "broken"})
        self.assertEqual(tables["intact"], written["intact"])
        self.assertEqual(tables["broken"], written["broken"])
        # A rigid rotation moves no spring in the node frames: the forces are round-off at
        # every angle (docs/model.md §8), while the Born model's shear spring sees the
        # rotation as a shear (paper Fig. 1): its force grows with the angle.
        for row in tables["intact"] + tables["broken"]:
            self.assertLess(row["node_frame_chords"], 1e-12, row)
        born = [row["born"] for row in tables["intact"] if row["theta_deg"] <= 90]
        self.assertEqual(born, sorted(born))
        self.assertGreater(born[-1], 1e3 * born[0])

    def test_cantilever_rows_and_files_equal_the_cli(self):
        cli_out = os.path.join(self.tmp, "cantilever_cli")
        r = cli("verify", "cantilever", "--out", cli_out)
        self.assertEqual(r.returncode, 0, r.stderr)
        py_out = pathlib.Path(self.tmp) / "cantilever_py"
        lines = []
        rows = lsma.verify("cantilever", out=py_out, progress=lines.append, threads=1)
        written = read_json(os.path.join(cli_out, "cantilever.json"))
        self.assertIsInstance(rows, list)
        self.assertEqual(rows, written["rows"])
        # The files of `lsma verify cantilever --out DIR`, the study's own the same.
        self.assertEqual(sorted(os.listdir(py_out)), sorted(os.listdir(cli_out)))
        self.assertEqual(read_json(py_out / "cantilever.json"), written)
        self.assertEqual((py_out / "cantilever.md").read_text(),
                         pathlib.Path(cli_out, "cantilever.md").read_text())
        # The CLI's progress lines (stderr), to the callable.
        cli_lines = r.stderr.splitlines()
        self.assertEqual(len(lines), 2, lines)
        self.assertEqual(lines[0], cli_lines[0])
        self.assertTrue(lines[1].startswith("verify: cantilever done in "), lines[1])

        # Euler-Bernoulli (paper §6.1): delta = F l^3 / (3 E I), I = b h^3 / 12, with
        # l = 1, h = b = 0.01 m, E = 200 GPa, F = 10 N.
        l, h, b, E, F = 1.0, 0.01, 0.01, 200e9, 10.0
        delta = F * l**3 / (3 * E * b * h**3 / 12)
        self.assertAlmostEqual(delta, 0.02, places=15)
        for row in rows:
            self.assertAlmostEqual(row["error_percent"],
                                   abs(row["tip_deflection"] - delta) / delta * 100,
                                   delta=1e-9, msg=row)
        # The study's stated accuracy (docs/verification.md): LSMA at 800x8 cells within
        # 0.5 % of beam theory; OPT at 400x4 within 0.1 %.
        by = {(r["model"], r["lattice"], r["reading"], r["diagonal"]): r for r in rows}
        fine = by[("lsma", "800x8", "cells", "alternating")]
        self.assertTrue(fine["convergence_row"])
        self.assertLess(abs(fine["tip_deflection"] - delta) / delta, 0.005)
        opt = by[("opt", "400x4", "cells", "alternating")]
        self.assertLess(abs(opt["tip_deflection"] - delta) / delta, 0.001)


class CrackTest(unittest.TestCase):
    """One CT run, written to DIR by a Simulation, read back by crack(DIR) and crack(sim)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="lsma_test_crack_"))
        cls.run_dir = cls.tmp / "ct"
        cls.sim = lsma.Simulation(lsma.Deck.load(CT, CT_SET))
        cls.summary = cls.sim.run(out=str(cls.run_dir), progress=False)

    def assert_same_json(self, got, expected, d):
        """crack.json of the CLI in another copy of the run: the same but for run.dir."""
        self.assertEqual(got["run"]["dir"], str(d))
        self.assertEqual({**got, "run": {**got["run"], "dir": None}},
                         {**expected, "run": {**expected["run"], "dir": None}})

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def copy_of_run(self, name):
        d = self.tmp / name
        shutil.copytree(self.run_dir, d)
        return d

    def cli_crack(self, d, *options):
        r = cli("crack", str(d), "--no-figure", "--quiet", *options)
        self.assertEqual(r.returncode, 0, r.stderr)
        return read_json(d / "crack.json")

    def assert_same_analysis(self, from_dir, from_sim):
        self.assertEqual(set(from_dir), set(from_sim))
        for key in from_dir:
            if key != "run":
                self.assertEqual(from_dir[key], from_sim[key], key)
        # The run block describes the source: the same break log and options.
        for key in ["breaks", "notch_tip", "direction_given"]:
            self.assertEqual(from_dir["run"][key], from_sim["run"][key], key)
        self.assertEqual(from_sim["run"]["dir"], None)
        self.assertEqual(from_sim["run"]["deck_file"], CT)

    def test_crack_dir_is_the_cli_and_crack_sim_agrees(self):
        self.assertEqual(self.summary["dynamics"]["stopped_by"], "crack_at_bottom")
        expected = self.cli_crack(self.copy_of_run("cli"))
        d = self.copy_of_run("py")
        got = lsma.crack(d)  # a PathLike
        self.assert_same_json(got, expected, d)
        self.assertEqual(read_json(d / "crack.json"), got)  # written, as the CLI does
        from_sim = lsma.crack(self.sim)
        self.assert_same_analysis(got, from_sim)
        self.assertFalse(os.path.exists(self.run_dir / "crack.json"))  # crack(sim) writes nothing
        # Independent of the tracker: every broken spring of the Simulation's log is one event,
        # a nucleation, a growth or a link-up.
        n = len(self.sim.breaks)
        self.assertGreater(n, 100)
        self.assertEqual(from_sim["events"], n)
        self.assertEqual(from_sim["run"]["breaks"], n)
        self.assertEqual(from_sim["nucleations"] + from_sim["growth"] + from_sim["link_up_count"], n)
        # The Rayleigh speed of the concrete (E = 36 GPa, nu = 0.18, rho = 2400, plane stress):
        # the root of (2 - x^2)^2 = 4 sqrt(1 - x^2 k) sqrt(1 - x^2), x = c_R / c_s, found here
        # by bisection, with c_p of plane stress.
        E, nu, rho = 36e9, 0.18, 2400.0
        cs2, cp2 = E / (2 * rho * (1 + nu)), E / (rho * (1 - nu * nu))
        lo, hi = 0.5, 0.99
        for _ in range(100):
            x = 0.5 * (lo + hi)
            g = (2 - x * x) ** 2 - 4 * math.sqrt(1 - x * x * cs2 / cp2) * math.sqrt(1 - x * x)
            lo, hi = (x, hi) if g < 0 else (lo, x)
        self.assertAlmostEqual(from_sim["rayleigh_speed"], x * math.sqrt(cs2),
                               delta=1e-9 * math.sqrt(cs2))
        self.assertEqual(from_sim["rayleigh_speed_from"], "material concrete")

    def test_options_are_the_cli_options(self):
        # The CT notch tip (examples/compact_tension/ct.geo) and its centre line, downward.
        tip, direction = (0.1, 0.136), (0.0, -1.0)
        gauges = [(0.05, 0.1, 0.15, 0.1), (0.05, 0.06, 0.15, 0.06)]
        expected = self.cli_crack(self.copy_of_run("cli_options"), "--notch-tip", "0.1,0.136",
                                  "--direction", "0,-1", "--depth", "0.068", "--gauge",
                                  "0.05,0.1,0.15,0.1", "--gauge", "0.05,0.06,0.15,0.06",
                                  "--rayleigh-speed", "2200", "--window", "1e-5",
                                  "--min-advance", "0.01", "--max-step", "0.01",
                                  "--root-tolerance", "0.012")
        options = dict(notch_tip=tip, direction=direction, depth=0.068, gauges=gauges,
                       rayleigh_speed=2200, window=1e-5, min_advance=0.01, max_step=0.01,
                       root_tolerance=0.012)
        d = self.copy_of_run("py_options")
        got = lsma.crack(str(d), **options)
        self.assert_same_json(got, expected, d)
        self.assertEqual(got["rayleigh_speed"], 2200.0)
        self.assertEqual(got["rayleigh_speed_from"], "option")
        self.assertEqual(got["run"]["notch_tip"], [0.1, 0.136])
        self.assertTrue(got["run"]["direction_given"])
        self.assertEqual([g["line"] for g in got["gauges"]], [list(g) for g in gauges])
        self.assert_same_analysis(got, lsma.crack(self.sim, **options))

    def test_bad_folders_are_the_cli_messages(self):
        empty = self.tmp / "empty"
        empty.mkdir()
        for d in [empty, self.tmp / "nowhere"]:
            r = cli("crack", str(d), "--no-figure")
            self.assertEqual(r.returncode, 2)
            with self.assertRaises(lsma.InputError) as e:
                lsma.crack(str(d))
            self.assertEqual(str(e.exception), r.stderr.strip())
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(empty)
        self.assertIn("summary.json: missing (the run's summary)", str(e.exception))
        with self.assertRaises(TypeError) as e:
            lsma.crack(42)
        self.assertIn("not int", str(e.exception))

    def test_simulations_without_a_break_log_are_refused(self):
        fresh = lsma.Simulation(lsma.Deck.load(CT, CT_SET))
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(fresh)
        message = ("lsma.crack: the Simulation has not run to its end (call run(), or step() "
                   "until done)")
        self.assertEqual(str(e.exception), message)
        fresh.step(10)  # part of the run: not yet its break log
        self.assertFalse(fresh.done)
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(fresh)
        self.assertEqual(str(e.exception), message)
        static = lsma.Simulation(lsma.Deck.load(CANTILEVER))
        static.run(progress=False)
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(static)
        self.assertEqual(str(e.exception), "lsma.crack: " + CANTILEVER + ": not a dynamic "
                         "[fracture] run (the tracker reads the broken springs of one)")

    def test_bad_options_are_the_cli_checks(self):
        d = self.copy_of_run("bad_options")
        # (keyword, value, CLI option, its text, the message after the option's name)
        cases = [
            ("depth", -1.0, "--depth", "-1", "-1 must be a finite number > 0"),
            ("rayleigh_speed", 0, "--rayleigh-speed", "0", "0 must be a finite number > 0"),
            ("window", float("inf"), "--window", "inf", "inf must be a finite number > 0"),
            ("min_advance", -2e-3, "--min-advance", "-2e-3", "-0.002 must be a finite number > 0"),
            ("max_step", 0.0, "--max-step", "0", "0 must be a finite number > 0"),
            ("root_tolerance", -1, "--root-tolerance", "-1", "-1 must be a finite number > 0"),
        ]
        for key, value, option, text, message in cases:
            r = cli("crack", str(d), "--no-figure", option + "=" + text)
            self.assertEqual(r.returncode, 2)
            self.assertEqual(r.stderr.strip(), option + ": " + message)
            for source in [d, self.sim]:
                with self.assertRaises(lsma.InputError) as e:
                    lsma.crack(source, **{key: value})
                self.assertEqual(str(e.exception), key + ": " + message)
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(self.sim, depth="1")
        self.assertEqual(str(e.exception), "depth: `'1'` must be a finite number > 0")
        r = cli("crack", str(d), "--no-figure", "--direction", "0,0")
        self.assertEqual(r.stderr.strip(), "--direction: `0,0` is the zero vector")
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(self.sim, direction=(0, 0))
        self.assertEqual(str(e.exception), "direction: `(0, 0)` is the zero vector")
        r = cli("crack", str(d), "--no-figure", "--notch-tip", "1,2,3")
        self.assertEqual(r.stderr.strip(), "--notch-tip: `1,2,3` is not 2 numbers X,Y")
        for tip in [(1, 2, 3), (1, float("nan")), "1,2", 5]:
            with self.assertRaises(lsma.InputError) as e:
                lsma.crack(self.sim, notch_tip=tip)
            self.assertEqual(str(e.exception), f"notch_tip: `{tip!r}` is not 2 numbers X,Y")
        r = cli("crack", str(d), "--no-figure", "--gauge", "1,1,1,1")
        self.assertEqual(r.stderr.strip(), "--gauge: `1,1,1,1` has zero length")
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(self.sim, gauges=[(1, 1, 1, 1)])
        self.assertEqual(str(e.exception), "gauges: `(1, 1, 1, 1)` has zero length")
        with self.assertRaises(lsma.InputError) as e:
            lsma.crack(self.sim, gauges=[(0, 0, 1)])
        self.assertEqual(str(e.exception), "gauges: `(0, 0, 1)` is not 4 numbers X0,Y0,X1,Y1")
        self.assertFalse(os.path.exists(d / "crack.json"))  # refused before anything ran


if __name__ == "__main__":
    unittest.main(verbosity=2)
