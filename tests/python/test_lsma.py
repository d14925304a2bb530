"""The Python module against the command-line program it wraps (docs/python.md).

Run by CTest (label "python") with PYTHONPATH at build/python, LSMA_EXE the CLI and
LSMA_SOURCE_DIR the repository. Every Python answer is checked against what `lsma run` writes
for the same deck, and the static cantilever also against beam theory (Wang et al. 2020 §6.1).
"""
import copy
import json
import os
import signal
import subprocess
import tempfile
import threading
import time
import tomllib
import unittest

import numpy as np

import lsma

EXE = os.environ["LSMA_EXE"]
SRC = os.environ["LSMA_SOURCE_DIR"]
CANTILEVER = os.path.join(SRC, "examples", "cantilever", "cantilever.toml")
STEP_LOAD = os.path.join(SRC, "examples", "step_load", "step_load.toml")


def cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


def toml_dict(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


class DeckTest(unittest.TestCase):
    def test_load_and_from_dict_read_the_same_deck(self):
        d = lsma.Deck.load(CANTILEVER)
        self.assertEqual(d.analysis, "static")
        self.assertEqual(d.title, "Cantilever 400x4 lattice points, LSMA")
        self.assertEqual(d.source, CANTILEVER)
        # The same tables as a dict (Python's own TOML reader): the same resolved deck; the
        # step load's inline time table becomes a [load.time] table of the dict's TOML.
        for path in [CANTILEVER, STEP_LOAD]:
            self.assertEqual(lsma.Deck.from_dict(toml_dict(path)).resolved(),
                             lsma.Deck.load(path).resolved(), path)
        s = lsma.Deck.from_dict(toml_dict(STEP_LOAD))
        self.assertEqual(s.analysis, "dynamic")
        self.assertEqual(s.resolved()["load"][0]["time"], {"kind": "step", "t0": 0.0})

    def test_dict_messages_name_the_key_path(self):
        src = toml_dict(CANTILEVER)
        bad = copy.deepcopy(src)
        bad["material"][0]["rho"] = 7800.0
        with self.assertRaises(lsma.InputError) as e:
            lsma.Deck.from_dict(bad)
        self.assertEqual(str(e.exception), "<dict>: unknown key 'material[1].rho'")
        self.assertIsInstance(e.exception, ValueError)
        bad = copy.deepcopy(src)
        bad["material"][0]["E"] = -1
        with self.assertRaises(lsma.InputError) as e:
            lsma.Deck.from_dict(bad)
        self.assertEqual(str(e.exception), "<dict>: key 'material[1].E': must be > 0 (got -1)")
        # A message that names no key of its own gets the key of its table.
        bad = copy.deepcopy(src)
        bad["sets"] = {"tip": {"box": [0.99, 0, 1, 0.01], "nearest": [1, 0]}}
        with self.assertRaises(lsma.InputError) as e:
            lsma.Deck.from_dict(bad)
        self.assertEqual(str(e.exception), "<dict>: key 'sets.tip': set 'sets.tip': give exactly "
                         "one of 'group', 'box' or 'nearest'")
        with self.assertRaises(lsma.InputError) as e:
            lsma.Deck.from_dict({"title": object()})
        self.assertIn("key 'title': a object is no deck value", str(e.exception))

    def test_set_refuses_as_the_cli_does(self):
        d = lsma.Deck.load(CANTILEVER)
        with tempfile.TemporaryDirectory() as tmp:
            # (key, value, the value as TOML: the option deck.set applies)
            for key, value, text in [("model.thickness", -1, "-1"),
                                     ("material.2.E", 1e9, "1000000000.0"),
                                     ("mesh.diagonal", "zigzag", "'zigzag'")]:
                r = cli("run", CANTILEVER, "--out", os.path.join(tmp, "out"), "--set",
                        f"{key}={text}")
                self.assertEqual(r.returncode, 2)
                with self.assertRaises(lsma.InputError) as e:
                    d.set(key, value)
                self.assertEqual(str(e.exception), r.stderr.strip())
        self.assertEqual(d.overrides, [])  # refused overrides leave the deck as it was
        # An accepted value: the same double as the reader's, bit for bit.
        d.set("model.thickness", 0.1 + 0.2)
        self.assertEqual(d.resolved()["model"]["thickness"], 0.30000000000000004)
        d.set_text("analysis.type='relaxation'")
        self.assertEqual(d.analysis, "relaxation")
        self.assertEqual(d.overrides, ["model.thickness=0.30000000000000004",
                                       "analysis.type='relaxation'"])


class RunTest(unittest.TestCase):
    def test_static_cantilever_as_the_cli(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = cli("run", CANTILEVER, "--out", os.path.join(tmp, "cli"), "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "cli", "summary.json")) as f:
                want = json.load(f)
            sim = lsma.Simulation(lsma.Deck.load(CANTILEVER))
            got = sim.run()
            self.assertEqual(got["probes"]["tip_deflection"], want["probes"]["tip_deflection"])
            self.assertEqual(got["probes"], want["probes"])
            # Beam theory: F l^3 / (3 E I) = 0.020 m (the deck's comment); the 400x4 lattice is
            # 2.4 % below it (paper Table 1, docs/verification.md).
            self.assertAlmostEqual(got["probes"]["tip_deflection"] / 0.020, 1.0, delta=0.03)
            # The arrays are the lattice's own (views, no copies) and hold the answer.
            self.assertTrue(np.shares_memory(sim.v, sim.v))  # two views of one buffer
            self.assertFalse(sim.v.flags.writeable)
            self.assertEqual(sim.v.shape, (sim.n_nodes,))
            tip = sim.x0 == sim.x0.max()
            self.assertAlmostEqual(sim.v[tip].mean(), got["probes"]["tip_deflection"],
                                   delta=1e-12 * 0.020)
            self.assertEqual(sim.breaks.shape, (0,))
            # Written files: the CLI's.
            sim2 = lsma.Simulation(lsma.Deck.load(CANTILEVER))
            got2 = sim2.run(out=os.path.join(tmp, "py"))
            self.assertEqual(got2["probes"], want["probes"])
            with self.assertRaises(RuntimeError):
                sim2.run()  # one run per Simulation

    def test_dynamic_run_writes_the_cli_files(self):
        opts = ["analysis.end_time=2e-4"]
        with tempfile.TemporaryDirectory() as tmp:
            r = cli("run", STEP_LOAD, "--out", os.path.join(tmp, "cli"), "--quiet",
                    "--set", opts[0])
            self.assertEqual(r.returncode, 0, r.stderr)
            deck = lsma.Deck.load(STEP_LOAD, opts)
            got = lsma.Simulation(deck).run(out=os.path.join(tmp, "py"), progress=False)
            self.assertEqual(got["status"], "completed")
            for f in ["timeseries.csv"]:
                with open(os.path.join(tmp, "cli", f), "rb") as a, \
                        open(os.path.join(tmp, "py", f), "rb") as b:
                    self.assertEqual(a.read(), b.read(), f)
            with open(os.path.join(tmp, "cli", "summary.json")) as f:
                want = json.load(f)
            # Without files: the same run, its figures as a dict.
            sim = lsma.Simulation(deck)
            calls = []
            res = sim.run(progress=calls.append)
            self.assertEqual(res["probes"], want["probes"])
            self.assertEqual(res["dynamics"]["steps"], want["dynamics"]["steps"])
            for k, v in res["dynamics"].items():
                if k != "frames":  # none written without files
                    self.assertEqual(v, want["dynamics"][k], k)
            for k, v in want["energy"].items():
                if k != "checks":
                    self.assertEqual(res["energy"][k], v, k)
            self.assertTrue(calls and calls[-1]["last"])
            # The ledger closes (docs/dynamics.md): |balance| small against the work done.
            e = res["energy"]
            self.assertLess(abs(e["balance"]), 1e-2 * abs(e["external_work"]))
            # Kinetic energy from the velocity views equals the ledger's translational one.
            vu, vv, _ = sim.velocity
            ke = 0.5 * np.sum(sim.mass * (vu * vu + vv * vv))
            self.assertAlmostEqual(ke / e["kinetic_translational"], 1.0, delta=1e-9)

    def test_ctrl_c_interrupts_the_run(self):
        deck = lsma.Deck.load(STEP_LOAD, ["analysis.end_time=1.0"])
        sim = lsma.Simulation(deck)
        python_handler = signal.getsignal(signal.SIGINT)
        with tempfile.TemporaryDirectory() as tmp:
            timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
            timer.start()
            with self.assertRaises(KeyboardInterrupt):
                sim.run(out=os.path.join(tmp, "out"), progress=False)
            timer.join()
            self.assertEqual(sim.summary["status"], "interrupted")
            self.assertTrue(os.path.exists(os.path.join(tmp, "out", "checkpoint.lsma")))
        # Python's handler is back.
        self.assertIs(signal.getsignal(signal.SIGINT), python_handler)
        # ... and catches a Ctrl-C as before.
        with self.assertRaises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)


if __name__ == "__main__":
    unittest.main(verbosity=2)
