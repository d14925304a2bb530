"""The same results from Python as from the CLI (docs/python.md, "Same results as the CLI").

Run by CTest (label "python") with PYTHONPATH at build/python, LSMA_EXE the CLI and
LSMA_SOURCE_DIR the repository. Each deck below is run by `lsma run DECK --out A` and by
`lsma.Simulation(lsma.Deck.load(DECK)).run(out=B)`: every file of A and B must be byte for
byte the same (time series, break log, VTU frames and their .pvd indexes, the static VTU
files), and summary.json the same value for value apart from the measured wall-clock times.
The in-memory run (`run()`, no files) must give the figures of A's summary.json exactly, and
`sim.breaks` the rows of A's breaks.csv. Both programs run one analysis code (run/); what this
checks is that the module reads the deck, builds the problem and calls the run as `lsma run`
does, with nothing of its own in between.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

# summary.json records the OpenMP wait policy (run/run_control.hpp). The CLI and the package
# each make it passive by default, marking it as their default; set here, before the import,
# the same user-given policy holds for the module and the CLI's processes, and summary.json
# says the same in both. (CTest sets it already; test_lsma.py checks the defaults.)
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import lsma  # noqa: E402  (after the environment above)

EXE = os.environ["LSMA_EXE"]
SRC = os.environ["LSMA_SOURCE_DIR"]
# The decks of issue 16: a dynamic run without fracture, one with fracture (breaks.csv) and
# a stop rule, and the static analysis on a structured and on a Gmsh lattice.
DECKS = [
    "examples/step_load/step_load.toml",
    "examples/compact_tension/ct.toml",
    "examples/cantilever/cantilever.toml",
    "examples/cantilever/cantilever_gmsh.toml",
]


def is_timing(key):
    """summary.json's measured wall-clock times: `timings_seconds` (every entry),
    `dynamics.steps_per_second`, `solver.factor_seconds` and `solver.refinement_seconds`.
    They are the only numbers two runs of one deck may not share."""
    return key.endswith("seconds") or key.endswith("per_second")


def without_timings(j, path=""):
    """j with each timing replaced by "<time>": its key is still compared, its value not.
    Returns (the copy, the paths replaced)."""
    found = []

    def walk(v, p):
        if isinstance(v, dict):
            out = {}
            for k, x in v.items():
                q = f"{p}.{k}" if p else k
                if is_timing(k):
                    found.append(q)
                    out[k] = "<time>"
                else:
                    out[k] = walk(x, q)
            return out
        if isinstance(v, list):
            return [walk(x, f"{p}[{i}]") for i, x in enumerate(v)]
        return v

    return walk(j, path), found


def files_of(d):
    """Relative paths of every file under d, sorted."""
    out = []
    for root, _, names in os.walk(d):
        for n in names:
            out.append(os.path.relpath(os.path.join(root, n), d))
    return sorted(out)


def differences(a, b, ignore_keys=()):
    """What differs between the output folders a and b: files present in one only, files
    whose bytes differ, and for summary.json the keys whose values differ once the timings
    (and ignore_keys, top level) are set aside. An empty list: the same results."""
    diff = []
    fa, fb = files_of(a), files_of(b)
    if fa != fb:
        diff.append(f"file lists differ: only in A {sorted(set(fa) - set(fb))}, "
                    f"only in B {sorted(set(fb) - set(fa))}")
    for f in sorted(set(fa) & set(fb)):
        with open(os.path.join(a, f), "rb") as x, open(os.path.join(b, f), "rb") as y:
            ba, bb = x.read(), y.read()
        if f != "summary.json":
            if ba != bb:
                at = next((i for i, (p, q) in enumerate(zip(ba, bb)) if p != q),
                          min(len(ba), len(bb)))
                diff.append(f"{f}: bytes differ (first at offset {at}; sizes {len(ba)}, "
                            f"{len(bb)})")
            continue
        ja, ta = without_timings(json.loads(ba))
        jb, tb = without_timings(json.loads(bb))
        if ta != tb:
            diff.append(f"summary.json: timings at different keys: {ta} / {tb}")
        for k in sorted(set(ja) | set(jb)):
            if k in ignore_keys:
                continue
            if ja.get(k, "<absent>") != jb.get(k, "<absent>"):
                diff.append(f"summary.json: '{k}' differs: {ja.get(k, '<absent>')!r} / "
                            f"{jb.get(k, '<absent>')!r}")
    return diff


def cli_run(deck, out, *extra):
    r = subprocess.run([EXE, "run", deck, "--out", out, "--quiet", *extra], cwd=SRC,
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"lsma run {deck} failed ({r.returncode}): {r.stderr}")


def python_run_in_process(deck, out, overrides=()):
    """The module in this process; the deck path as given to the CLI, from the same working
    directory (summary.json's "deck", "deck_file" and resolved_deck.mesh.file come from it)."""
    cwd = os.getcwd()
    os.chdir(SRC)
    try:
        d = lsma.Deck.load(deck, list(overrides))
        sim = lsma.Simulation(d)
        summary = sim.run(out=out, progress=False) if out else sim.run(progress=False)
        return sim, summary
    finally:
        os.chdir(cwd)


def python_run_in_subprocess(deck, out, threads):
    """The module in a fresh interpreter with OMP_NUM_THREADS=threads: libgomp takes its team
    size from the environment when it is loaded, and the module has no thread option."""
    code = ("import sys, lsma; lsma.Simulation(lsma.Deck.load(sys.argv[1]))"
            ".run(out=sys.argv[2], progress=False)")
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    r = subprocess.run([sys.executable, "-c", code, deck, out], cwd=SRC, env=env,
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"python run of {deck} failed: {r.stderr}")


def read_breaks_csv(path):
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[0] == "time,step,spring,x,y,strain,threshold,mode", lines[0]
    return [ln.split(",") for ln in lines[1:] if ln]


class CliParityTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # One CLI run per deck, shared by the tests (each test writes its own B).
        cls.tmp = tempfile.mkdtemp(prefix="lsma_parity_")
        cls.cli_out = {}
        for deck in DECKS:
            a = os.path.join(cls.tmp, "cli_" + os.path.basename(deck)[:-5])
            cli_run(deck, a)
            cls.cli_out[deck] = a

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def summary_a(self, deck):
        with open(os.path.join(self.cli_out[deck], "summary.json")) as f:
            return json.load(f)

    def test_the_comparison_sees_one_byte(self):
        # The comparison itself: A against a copy of A with one byte changed, in each kind of
        # file, must report that file (a parity test that cannot fail checks nothing).
        a = self.cli_out["examples/compact_tension/ct.toml"]
        self.assertEqual(differences(a, a), [])
        for f in ["timeseries.csv", "breaks.csv", "lattice.pvd",
                  os.path.join("frames", "springs_0000000.vtu")]:
            b = os.path.join(self.tmp, "mutant")
            shutil.rmtree(b, ignore_errors=True)
            shutil.copytree(a, b)
            p = os.path.join(b, f)
            with open(p, "r+b") as h:
                data = bytearray(h.read())
                data[len(data) // 2] ^= 0x01
                h.seek(0)
                h.write(data)
            d = differences(a, b)
            self.assertEqual(len(d), 1, d)
            self.assertTrue(d[0].startswith(f + ": bytes differ"), d)
        # ... and a number of summary.json that is not a timing.
        with open(os.path.join(b, "summary.json")) as h:
            j = json.load(h)
        j["energy"]["elastic"] = j["energy"]["elastic"] * (1 + 2**-52)
        with open(os.path.join(b, "summary.json"), "w") as h:
            json.dump(j, h)
        self.assertTrue(any("'energy' differs" in x for x in differences(a, b)))

    def test_files_are_the_cli_files(self):
        for deck in DECKS:
            with self.subTest(deck=deck):
                a = self.cli_out[deck]
                b = os.path.join(self.tmp, "py_" + os.path.basename(a)[4:])
                python_run_in_process(deck, b)
                self.assertEqual(differences(a, b), [])
                want = {"examples/step_load/step_load.toml": {"timeseries.csv", "lattice.pvd",
                                                              "springs.pvd"},
                        "examples/compact_tension/ct.toml": {"timeseries.csv", "breaks.csv",
                                                             "lattice.pvd", "springs.pvd"},
                        }.get(deck, {"lattice.vtu", "springs.vtu"})
                self.assertLessEqual(want | {"summary.json"}, set(files_of(a)), deck)
                # The comparison above set the timings aside: they are there, under those keys.
                _, timed = without_timings(self.summary_a(deck))
                self.assertIn("timings_seconds", timed)
                # Nothing path-dependent was set aside: both got the same deck path from the same
                # working directory, and no file names the output folder (the .pvd files index
                # the frames by relative names), as this checks.
                for f in files_of(a):
                    if f.endswith((".json", ".pvd", ".csv")):
                        with open(os.path.join(a, f), "rb") as h:
                            self.assertNotIn(os.path.basename(a).encode(), h.read(), f)

    def test_in_memory_run_gives_the_cli_summary(self):
        for deck in DECKS:
            with self.subTest(deck=deck):
                want = self.summary_a(deck)
                sim, got = python_run_in_process(deck, None)
                if "dynamics" not in want:
                    # A static analysis returns summary.json's dict itself (no files: output 0 s).
                    self.assertEqual(without_timings(got)[0], without_timings(want)[0])
                    self.assertEqual(sim.breaks.shape, (0,))
                    continue
                # A dynamic run: summary.json's dict too, but for the frames (none written
                # without files) and the timings.
                g, w = without_timings(got)[0], without_timings(want)[0]
                self.assertEqual(g["dynamics"].pop("frames"), 0)
                self.assertGreater(w["dynamics"].pop("frames"), 0)
                self.assertEqual(g, w)
                # The break log: sim.breaks against breaks.csv. Integers exactly; the reals
                # as the CSV prints them (%.9g, fracture/break_log.cpp), text for text.
                rows = []
                csv = os.path.join(self.cli_out[deck], "breaks.csv")
                if "fracture" in want:
                    rows = read_breaks_csv(csv)
                    self.assertEqual(len(rows), want["fracture"]["broken"]
                                     + want["fracture"]["released"])
                    self.assertGreater(len(rows), 0)
                else:
                    self.assertFalse(os.path.exists(csv))
                self.assertEqual(len(sim.breaks), len(rows))
                for row, e in zip(rows, sim.breaks):
                    self.assertEqual(int(row[1]), int(e["step"]))
                    self.assertEqual(int(row[2]), int(e["spring"]))
                    for col, name in [(0, "time"), (3, "x"), (4, "y"), (5, "strain"),
                                      (6, "threshold")]:
                        self.assertEqual(row[col], "%.9g" % e[name], (name, row))
                    self.assertEqual(row[7], str(e["mode"]))

    def test_two_threads_write_the_same_files(self):
        # Results are bit-identical for any thread count (docs/deck.md "Running: threads",
        # docs/dynamics.md "Determinism and threads"). The CLI with --threads 2 and the module
        # with OMP_NUM_THREADS=2 against the one-thread run of each deck: every file the same,
        # summary.json apart from its timings and the thread count it records.
        for deck in DECKS:
            with self.subTest(deck=deck):
                a = self.cli_out[deck]
                c = os.path.join(self.tmp, "cli2_" + os.path.basename(a)[4:])
                p = os.path.join(self.tmp, "py2_" + os.path.basename(a)[4:])
                cli_run(deck, c, "--threads", "2")
                python_run_in_subprocess(deck, p, threads=2)
                self.assertEqual(differences(c, p), [])
                self.assertEqual(differences(a, c, ignore_keys=("threads", "thread_tuning")), [])
                with open(os.path.join(c, "summary.json")) as f:
                    self.assertEqual(json.load(f)["threads"], 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
