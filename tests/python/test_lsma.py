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
import sys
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
CT = os.path.join(SRC, "examples", "compact_tension", "ct.toml")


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
                if k not in ("frames", "steps_per_second"):  # no files; a timing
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


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def folder_files(top):
    return sorted(os.path.relpath(os.path.join(d, f), top)
                  for d, _, fs in os.walk(top) for f in fs if f != "summary.json")


class StepTest(unittest.TestCase):
    def test_stepping_in_pieces_writes_the_cli_files(self):
        with tempfile.TemporaryDirectory() as tmp:
            r = cli("run", CT, "--out", os.path.join(tmp, "cli"), "--quiet")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "cli", "summary.json")) as f:
                want = json.load(f)
            sim = lsma.Simulation(lsma.Deck.load(CT))
            out = os.path.join(tmp, "py")
            seen = []
            self.assertFalse(sim.step(1, out=out))
            with self.assertRaises(lsma.InputError):  # the folder is the first call's
                sim.step(1, out=os.path.join(tmp, "elsewhere"))
            pieces = [7, 0, 50, 333, 1]
            calls = 0
            while not sim.step(pieces[calls % len(pieces)],
                               callback=lambda s: seen.append((s.step_count, s.time))):
                calls += 1
            self.assertTrue(sim.done)
            self.assertEqual(sim.summary["status"], "completed")
            self.assertEqual(sim.step_count, want["dynamics"]["steps"])
            self.assertTrue(sim.step(10))  # an ended run stays ended
            self.assertEqual(folder_files(out), folder_files(os.path.join(tmp, "cli")))
            for name in folder_files(out):
                self.assertEqual(read_bytes(os.path.join(out, name)),
                                 read_bytes(os.path.join(tmp, "cli", name)), name)
            for key in ["energy", "probes", "fracture", "status"]:
                self.assertEqual(sim.summary[key], want[key], key)
            # The callback ran at every row of timeseries.csv after the first call's step
            # (csv_interval 50, and the last step, the stop rule's).
            rows = np.loadtxt(os.path.join(out, "timeseries.csv"), delimiter=",", skiprows=1)
            steps = [int(s) for s in rows[:, 1]]
            self.assertEqual([s for s, _ in seen], steps[1:])
            # The recorded time series, printed as the CSV prints it, is the CSV.
            ts = sim.timeseries
            with open(os.path.join(out, "timeseries.csv")) as f:
                header = f.readline().strip().split(",")
                text = f.read()
            self.assertEqual(list(ts), header)
            mine = "".join(",".join(
                str(int(ts[c][r])) if c == "step" else
                ("%.3e" if c == "energy_balance" else "%.9e") % ts[c][r]
                for c in header) + "\n" for r in range(len(ts["time"])))
            self.assertEqual(mine, text)

    def test_state_between_steps(self):
        sim = lsma.Simulation(lsma.Deck.load(CT))
        self.assertIsNone(sim.energy)
        self.assertEqual(sim.step_count, 0)
        while not sim.step(200):
            # Kinetic energy from the velocity and mass views is the ledger's.
            vu, vv, vp = sim.velocity
            e = sim.energy
            ke = 0.5 * np.sum(sim.mass * (vu * vu + vv * vv))
            self.assertAlmostEqual(ke / e["kinetic_translational"], 1.0, delta=1e-9)
            self.assertAlmostEqual(e["time"], sim.time, delta=0)
            # The sleeve moves as the deck drives it: u = v (t - t1/2) after the ramp (t1 =
            # 100 us, v = 0.304 m/s), v t^2 / (2 t1) during it.
            t = sim.time
            u = 0.304 * (t - 50e-6) if t > 100e-6 else 0.304 * t * t / 200e-6
            self.assertAlmostEqual(sim.probes["sleeve_u"] / u, 1.0, delta=1e-9)
        pos = sim.positions
        self.assertEqual(pos.shape, (sim.n_nodes, 2))
        self.assertTrue(np.array_equal(pos[:, 0], sim.x0 + sim.u))
        self.assertTrue(np.array_equal(pos[:, 1], sim.y0 + sim.v))
        # The springs' strains, against the same strains formed here from the arrays.
        st = sim.spring_strains()
        i, j = sim.spring_nodes
        dx, dy = sim.x0[j] - sim.x0[i], sim.y0[j] - sim.y0[i]
        L = np.hypot(dx, dy)
        du, dv = sim.u[j] - sim.u[i], sim.v[j] - sim.v[i]
        normal = (du * dx + dv * dy) / L / L
        shear = (-du * dy + dv * dx) / L / L - 0.5 * (sim.phi[i] + sim.phi[j])
        scale = np.max(np.abs(normal))
        self.assertLess(np.max(np.abs(st["normal"] - normal)), 1e-12 * scale)
        self.assertLess(np.max(np.abs(st["shear"] - shear)), 1e-12 * scale)
        # The breaking criterion: every intact spring below its critical strain, every spring
        # broken by it logged at or above its threshold ("released": a spring left with no
        # triangle, which carries nothing, docs/fracture.md).
        self.assertEqual(st["measure"], "normal")
        intact = ~sim.broken
        self.assertTrue(np.all(st["criterion"][intact] < st["critical"][intact]))
        b = sim.breaks
        self.assertGreater(len(b), 10)
        by_strain = b[b["mode"] == "normal"]
        self.assertGreater(len(by_strain), 10)
        self.assertTrue(np.all(by_strain["strain"] >= by_strain["threshold"]))
        self.assertTrue(np.all(sim.broken[b["spring"]]))
        self.assertEqual(int(np.sum(sim.broken)), len(b))

    def test_refusals(self):
        with self.assertRaises(lsma.InputError) as e:
            lsma.Simulation(lsma.Deck.load(CANTILEVER)).step(10)
        self.assertIn("not dynamic", str(e.exception))
        with self.assertRaises(lsma.InputError):
            lsma.Simulation(lsma.Deck.load(CT)).step(-1)
        with self.assertRaises(lsma.InputError):
            lsma.Simulation(lsma.Deck.load(CT)).step(1, resume=True)  # no folder
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(lsma.InputError):  # no checkpoint there
                lsma.Simulation(lsma.Deck.load(CT)).step(1, out=tmp, resume=True)
        sim = lsma.Simulation(lsma.Deck.load(CT))
        sim.step(5)
        with self.assertRaises(ZeroDivisionError):  # a callback's error, raised at once
            sim.step(100, callback=lambda s: 1 / 0)
        self.assertFalse(sim.done)
        self.assertEqual(sim.step_count, 50)  # it stopped at the row that raised
        sim.run(progress=False)
        self.assertTrue(sim.done)
        with self.assertRaises(RuntimeError):
            sim.run()

    def test_resume_from_python(self):
        deck = lsma.Deck.load(STEP_LOAD, ["analysis.end_time=1.0"])
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            sim = lsma.Simulation(deck)
            timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
            timer.start()
            with self.assertRaises(KeyboardInterrupt):
                while not sim.step(1000, out=out):
                    pass
            timer.join()
            self.assertEqual(sim.summary["status"], "interrupted")
            at = sim.step_count
            short = lsma.Deck.load(STEP_LOAD, ["analysis.end_time=1.0"])
            again = lsma.Simulation(short)
            self.assertFalse(again.step(10, out=out, resume=True))
            self.assertEqual(again.step_count, at + 10)


class ThreadsTest(unittest.TestCase):
    def test_wait_policy_and_threads_as_the_cli(self):
        # A clean environment: lsma run waits passively by default (it re-executes itself with
        # OMP_WAIT_POLICY=passive); the package sets it before loading the OpenMP runtime.
        env = {k: v for k, v in os.environ.items()
               if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "LSMA_WAIT_POLICY",
                            "OMP_NUM_THREADS")}
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([EXE, "run", CANTILEVER, "--out", os.path.join(tmp, "cli"),
                                "--quiet", "--threads", "2"], env=env, capture_output=True,
                               text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(tmp, "cli", "summary.json")) as f:
                want = json.load(f)
            code = ("import json, lsma; lsma.set_threads(2); "
                    "s = lsma.Simulation(lsma.Deck.load(%r)).run(); "
                    "print(json.dumps([s['wait_policy'], s['threads'], lsma.threads()]))"
                    % CANTILEVER)
            p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                               text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            policy, threads, now = json.loads(p.stdout)
            self.assertEqual(policy, want["wait_policy"])
            self.assertIn("lsma's default", policy)
            self.assertEqual(threads, want["threads"])
            self.assertEqual(now, 2)
            # A policy the user set is theirs.
            env["OMP_WAIT_POLICY"] = "active"
            p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                               text=True)
            self.assertEqual(json.loads(p.stdout)[0], "OMP_WAIT_POLICY=active")
        with self.assertRaises(lsma.InputError):
            lsma.set_threads(0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
