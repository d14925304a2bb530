#!/usr/bin/python3
"""Times LAMMPS and lsma on the same-size 2D triangular spring network, one after the other.

LAMMPS: a periodic triangular lattice of N atoms and 3N harmonic bonds (6 neighbours per
atom), units lj, dimension 2, atom_style bond, bond_style harmonic, fix nve, no pair style,
small random initial velocities; "Loop time" and the Bond/Neigh/Comm/Modify breakdown are
read from the log. lsma: bench/lsma_bench_step (Google Benchmark) at the same N, the lsma
model (3x3 blocks, rotations), kernel and full ExplicitDynamics::step, 1 and 2 threads.
Printed: ns per bond-step (LAMMPS) and per spring-step (lsma), and their ratio.

  bench/lammps_compare.py [--nodes 1000000] [--steps 200] [--bench build/bench/lsma_bench_step]
                          [--mpi2] [--repetitions 3] [--keep DIR]

Standard library only. Installs the Debian package lammps (command lmp) if lmp is missing.
"""
import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def ensure_lmp():
    if shutil.which("lmp"):
        return
    print("lmp not found; installing the Debian package lammps", flush=True)
    cmd = ["apt-get", "install", "-y", "lammps"]
    if os.geteuid() != 0:
        cmd = ["sudo"] + cmd
    subprocess.run(cmd, check=True)
    if not shutil.which("lmp"):
        sys.exit("lammps is installed but provides no lmp command")


def lmp_packages():
    out = subprocess.run(["lmp", "-h"], capture_output=True, text=True).stdout
    m = re.search(r"Installed packages:\s*\n(.*?)\n\s*\n", out, re.S)
    return set(m.group(1).split()) if m else set()


def grid(nodes):
    """nx x ny atoms, ny even (the row offset of a triangular lattice must wrap)."""
    side = max(2, round(math.sqrt(nodes)))
    ny = side if side % 2 == 0 else side + 1
    return side, ny


def write_data(path, nx, ny):
    """Periodic triangular lattice, bond length 1: rows offset by half a spacing in turn."""
    h = math.sqrt(3.0) / 2.0
    n = nx * ny
    with open(path, "w") as f:
        f.write("lsma bench: periodic 2D triangular lattice, %d x %d\n\n" % (nx, ny))
        f.write("%d atoms\n%d bonds\n1 atom types\n1 bond types\n\n" % (n, 3 * n))
        f.write("0 %.10f xlo xhi\n0 %.10f ylo yhi\n-0.5 0.5 zlo zhi\n\n" % (nx * 1.0, ny * h))
        f.write("Atoms # bond\n\n")
        lines = []
        for j in range(ny):
            off = 0.5 * (j % 2)
            y = j * h
            base = j * nx + 1
            lines.extend("%d 1 1 %.10f %.10f 0\n" % (base + i, i + off, y) for i in range(nx))
            if len(lines) > 100000:
                f.write("".join(lines))
                lines = []
        f.write("".join(lines))
        f.write("\nBonds\n\n")
        lines = []
        b = 1
        for j in range(ny):
            up = ((j + 1) % ny) * nx + 1
            row = j * nx + 1
            # upper neighbours: columns i-1, i (even row) or i, i+1 (odd row)
            d = -1 if j % 2 == 0 else 0
            for i in range(nx):
                a = row + i
                lines.append("%d 1 %d %d\n%d 1 %d %d\n%d 1 %d %d\n" % (
                    b, a, row + (i + 1) % nx,
                    b + 1, a, up + (i + d) % nx,
                    b + 2, a, up + (i + d + 1) % nx))
                b += 3
            if len(lines) > 30000:
                f.write("".join(lines))
                lines = []
        f.write("".join(lines))


INPUT = """\
units           lj
dimension       2
boundary        p p p
atom_style      bond
read_data       {data}
mass            1 1.0
bond_style      harmonic
bond_coeff      1 100.0 1.0
# No pair style: ghost atoms must still reach bond partners across the periodic faces.
comm_modify     cutoff 2.0
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
velocity        all create 0.001 4928459 dist gaussian
fix             1 all nve
timestep        0.005
thermo          {steps}
run             {steps}
"""


def run_lammps(workdir, data, steps, launcher, label, extra=()):
    inp = os.path.join(workdir, "in.tri")
    with open(inp, "w") as f:
        f.write(INPUT.format(data=data, steps=steps))
    log = os.path.join(workdir, "log.%s" % label)
    cmd = launcher + ["lmp", "-in", inp, "-log", log, "-screen", "none"] + list(extra)
    t0 = time.time()
    subprocess.run(cmd, check=True, cwd=workdir)
    wall = time.time() - t0
    text = open(log).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        sys.exit("no 'Loop time' in %s" % log)
    parts = {}
    for name in ("Pair", "Bond", "Neigh", "Comm", "Output", "Modify", "Other"):
        mm = re.search(r"^%s\s*\|\s*([0-9.eE+-]+)\s*\|\s*([0-9.eE+-]+)" % name, text, re.M)
        if mm:
            parts[name] = float(mm.group(2))  # avg over ranks
    nb = re.search(r"^\s*(\d+)\s+bonds\s*$", text, re.M)
    neigh = re.search(r"Neighbor list builds = (\d+)", text)
    return {"label": label, "loop": float(m.group(1)), "procs": int(m.group(2)),
            "steps": int(m.group(3)), "atoms": int(m.group(4)), "bonds": int(nb.group(1)) if nb else None,
            "parts": parts, "neigh_builds": int(neigh.group(1)) if neigh else None, "wall": wall}


def run_lsma(bench, nodes, repetitions, min_time):
    cmd = [bench, "--nodes=%d" % nodes, "--benchmark_filter=BM_(Step|Kernel)/lsma",
           "--benchmark_format=json", "--benchmark_repetitions=%d" % repetitions,
           "--benchmark_min_time=%g" % min_time]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    best = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        key = (b["name"].split("/")[0], int(b["threads"]))
        v = b["ns_per_spring_step"]
        if key not in best or v < best[key]["ns"]:
            best[key] = {"ns": v, "springs": int(b["springs"]), "nodes": int(b["nodes"])}
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--nodes", type=int, default=1000000)
    ap.add_argument("--steps", type=int, default=0, help="LAMMPS steps (default: about 6e8 bond-steps)")
    ap.add_argument("--bench", default=os.path.join(REPO, "build", "bench", "lsma_bench_step"))
    ap.add_argument("--mpi2", action="store_true", help="also run LAMMPS on 2 MPI ranks")
    ap.add_argument("--repetitions", type=int, default=3, help="lsma benchmark repetitions (best is kept)")
    ap.add_argument("--min-time", type=float, default=0.5, help="lsma --benchmark_min_time [s]")
    ap.add_argument("--keep", help="directory for the data file and logs (kept)")
    a = ap.parse_args()

    ensure_lmp()
    if not os.path.exists(a.bench):
        sys.exit("%s not found: build with -DLSMA_BUILD_BENCH=ON" % a.bench)
    nx, ny = grid(a.nodes)
    n = nx * ny
    steps = a.steps or max(20, int(6e8 / (3 * n)))
    workdir = a.keep or tempfile.mkdtemp(prefix="lsma_lammps_")
    os.makedirs(workdir, exist_ok=True)
    data = os.path.join(workdir, "data.tri")
    print("uptime:%s" % subprocess.run(["uptime"], capture_output=True, text=True).stdout.rstrip())
    print("lattice: %d x %d = %d atoms, %d bonds; LAMMPS %d steps; files in %s" % (nx, ny, n, 3 * n, steps, workdir),
          flush=True)
    t0 = time.time()
    write_data(data, nx, ny)
    print("data file written in %.1f s" % (time.time() - t0), flush=True)

    runs = [run_lammps(workdir, data, steps, [], "serial")]
    pk = lmp_packages()
    if "OPENMP" in pk:
        for t in (1, 2):
            runs.append(run_lammps(workdir, data, steps, [], "omp%d" % t, ["-sf", "omp", "-pk", "omp", str(t)]))
    if a.mpi2 and shutil.which("mpirun"):
        launcher = ["mpirun", "-np", "2"]
        if os.geteuid() == 0:
            launcher += ["--allow-run-as-root"]
        launcher += ["--oversubscribe", "--bind-to", "none"]
        runs.append(run_lammps(workdir, data, steps, launcher, "mpi2"))

    lsma = run_lsma(a.bench, n, a.repetitions, a.min_time)

    print()
    print("LAMMPS (%s; packages: %s)" % (shutil.which("lmp"), "OPENMP" if "OPENMP" in pk else "no OPENMP"))
    print("  %-7s %5s %6s %9s %9s  %s" % ("run", "procs", "steps", "loop [s]", "ns/bond", "breakdown ns/bond-step"))
    for r in runs:
        bonds = r["bonds"] or 3 * n
        per = 1e9 / (r["steps"] * bonds)
        br = " ".join("%s %.2f" % (k, v * per) for k, v in r["parts"].items() if v > 0)
        r["ns"] = r["loop"] * per
        print("  %-7s %5d %6d %9.3f %9.2f  %s  (neighbour builds %s)" % (
            r["label"], r["procs"], r["steps"], r["loop"], r["ns"], br, r["neigh_builds"]))
    print()
    print("lsma (lsma model, %d nodes, %d springs; best of %d)" % (
        lsma[("BM_Step", 1)]["nodes"], lsma[("BM_Step", 1)]["springs"], a.repetitions))
    print("  %-24s %12s %12s %9s" % ("", "1 thread", "2 threads", "speedup"))
    for name, label in (("BM_Kernel", "kernel ns/spring-step"), ("BM_Step", "full step ns/spring-step")):
        t1, t2 = lsma[(name, 1)]["ns"], lsma[(name, 2)]["ns"]
        print("  %-24s %12.2f %12.2f %9.2f" % (label, t1, t2, t1 / t2))
    print()
    ser = runs[0]["ns"]
    step1 = lsma[("BM_Step", 1)]["ns"]
    print("ratio lsma full step / LAMMPS serial, per spring (bond) and step, 1 thread: %.3f  (%s)" % (
        step1 / ser, "lsma is cheaper or equal" if step1 <= ser else "lsma is dearer"))
    for r in runs[1:]:
        print("ratio lsma full step (%d threads) / LAMMPS %s: %.3f" % (
            r["procs"], r["label"], lsma[("BM_Step", min(2, r["procs"]))]["ns"] / r["ns"]))
    if not a.keep:
        shutil.rmtree(workdir)


if __name__ == "__main__":
    main()
