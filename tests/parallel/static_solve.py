#!/usr/bin/env python3
"""The distributed static solve against one process (docs/parallel.md, "Static solves (PETSc)").

Runs DECK once as one process (the sparse LDL^T) and once under `mpirun -np NP` with
analysis.distributed_solver = SOLVER (PETSc), both writing lattice.vtu with Float64 arrays, and
fails unless
  - the displacements (u, v) and the rotations phi of the two lattice.vtu agree:
    max |d_np - d_1| / max |d_1| <= TOL for each;
  - the field is not trivial (max |d_1| > 0) and the deck's probes agree to TOL relative;
  - summary.json says ranks 1 and NP, the PETSc run's solver names SOLVER and lists its solves.
Then, with --refusals: a bad distributed_solver value exits 2 with file:line:col and the key,
under mpirun and in one process, and writes nothing; a nonlinear deck under mpirun is refused.

Usage: static_solve.py LSMA MPIEXEC NP DECK OUT SOLVER [--tol 1e-9] [--refusals] [--set K=V]...
"""
import argparse
import json
import shutil
import struct
import subprocess
import sys
import zlib
from pathlib import Path


def fail(text):
    print("FAIL: " + text)
    sys.exit(1)


def point_arrays(path):
    """The Float64 point arrays of a binary (zlib, UInt64 headers) VTU file lsma wrote."""
    data = Path(path).read_bytes()
    mark = b'<AppendedData encoding="raw">\n_'
    at = data.index(mark)
    xml = data[:at].decode("utf-8")
    appended = data[at + len(mark):]
    out = {}
    pos = 0
    while True:
        pos = xml.find("<DataArray", pos)
        if pos < 0:
            break
        end = xml.index(">", pos)
        tag = xml[pos:end]
        pos = end
        attrs = dict(part.split("=", 1) for part in tag.split()[1:] if "=" in part)
        attrs = {k: v.strip('"/') for k, v in attrs.items()}
        if "Name" not in attrs or attrs.get("type") != "Float64":
            continue
        off = int(attrs["offset"])
        blocks, _, _ = struct.unpack_from("<3Q", appended, off)
        sizes = struct.unpack_from("<%dQ" % blocks, appended, off + 24)
        body = off + 24 + 8 * blocks
        raw = b""
        for s in sizes:
            raw += zlib.decompress(appended[body:body + s])
            body += s
        out[attrs["Name"]] = struct.unpack("<%dd" % (len(raw) // 8), raw)
    return out


def run(cmd, _what):
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def main():
    ap = argparse.ArgumentParser()
    for a in ("lsma", "mpiexec", "np", "deck", "out", "solver"):
        ap.add_argument(a)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--refusals", action="store_true")
    ap.add_argument("--set", action="append", default=[])
    args = ap.parse_args()
    out = Path(args.out)
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    sets = []
    for s in args.set + ['output.vtu_precision="float64"']:
        sets += ["--set", s]
    mpirun = [args.mpiexec, "-np", args.np, "--oversubscribe"]
    solver = ["--set", 'analysis.distributed_solver="%s"' % args.solver]

    rc, _, err = run([args.lsma, "run", args.deck, "--out", str(out / "one"), "--quiet"] + sets,
                     "one")
    if rc != 0:
        fail("one process: exit %d: %s" % (rc, err))
    rc, _, err = run(mpirun + [args.lsma, "run", args.deck, "--out", str(out / "np"), "--quiet"] +
                     sets + solver, "np")
    if rc != 0:
        fail("mpirun -np %s: exit %d: %s" % (args.np, rc, err))

    one = point_arrays(out / "one" / "lattice.vtu")
    many = point_arrays(out / "np" / "lattice.vtu")
    figures = {}
    for name, comps in (("displacement", (0, 1)), ("rotation", (0,))):
        a, b = one[name], many[name]
        if len(a) != len(b):
            fail("%s: %d values in one process, %d under mpirun" % (name, len(a), len(b)))
        width = 3 if name == "displacement" else 1
        scale = max(abs(a[i]) for i in range(len(a)) if i % width in comps)
        diff = max(abs(a[i] - b[i]) for i in range(len(a)) if i % width in comps)
        if name == "displacement" and not scale > 0:
            fail("the one-process displacements are all zero: nothing is compared")
        rel = diff / scale if scale > 0 else diff
        figures[name] = rel
        if not rel <= args.tol:
            fail("%s: max |d_np - d_1| / max |d_1| = %.3e > %.1e (%s)" % (name, rel, args.tol, out))

    s1 = json.loads((out / "one" / "summary.json").read_text())
    sn = json.loads((out / "np" / "summary.json").read_text())
    for name, v1 in s1["probes"].items():
        vn = sn["probes"][name]
        if not abs(vn - v1) <= args.tol * max(abs(v1), 1e-300):
            fail("probe %s: one process %.17g, mpirun %.17g" % (name, v1, vn))
    if s1.get("ranks") != 1 or sn.get("ranks") != int(args.np):
        fail("summary.json ranks: %s and %s (want 1 and %s)" % (s1.get("ranks"), sn.get("ranks"),
                                                                args.np))
    sol = sn["solver"]
    if sol.get("distributed_solver") != args.solver or not sol.get("petsc_solves"):
        fail("summary.json solver of the mpirun run: %s" % json.dumps(sol))
    if "petsc_solves" in s1["solver"]:
        fail("the one-process run reports PETSc solves")
    its = [p["iterations"] for p in sol["petsc_solves"]]
    print("%s -np %s %s: max rel. difference u,v %.2e, phi %.2e; PETSc solves %d, iterations %s, "
          "refinement steps %d, relative residual %.2e; setup %.3f s, solve %.3f s (one process: "
          "solve %.3f s)" %
          (Path(args.deck).name, args.np, args.solver, figures["displacement"], figures["rotation"],
           len(its), its, sol["refinement_steps"], sol["relative_residual"], sol["setup_seconds"],
           sn["timings_seconds"]["solve"], s1["timings_seconds"]["solve"]))

    if args.refusals:
        # A deck whose [analysis] names a solver that does not exist (a mesh of its own: the
        # deck must not read files relative to itself).
        text = Path(args.deck).read_text()
        if "[analysis]" in text or 'kind = "gmsh"' in text:
            fail("--refusals needs a rectangle deck without [analysis]")
        lines = text.rstrip("\n").split("\n") + ["", "[analysis]", 'type = "static"',
                                                 'distributed_solver = "amg"']
        bad = out / "bad_solver.toml"
        bad.write_text("\n".join(lines) + "\n")
        where_key = "%s:%d:" % (bad, len(lines))
        for launcher, where in ((mpirun, "mpirun"), ([], "one process")):
            dest = out / ("refused_" + where.replace(" ", "_"))
            rc, _, err = run(launcher + [args.lsma, "run", str(bad), "--out", str(dest), "--quiet"],
                             where)
            want = "key 'analysis.distributed_solver': \"amg\" is not one of"
            if rc != 2 or want not in err or where_key not in err:
                fail("%s, distributed_solver = \"amg\": exit %d (want 2), stderr `%s` (want `%s` "
                     "and `%s`)" % (where, rc, err, where_key, want))
            if dest.exists():
                fail("%s: refused, yet %s was written" % (where, dest))
        dest = out / "refused_nonlinear"
        rc, _, err = run(mpirun + [args.lsma, "run", args.deck, "--out", str(dest), "--quiet",
                                   "--set", 'analysis.type="nonlinear"'], "mpirun")
        if rc != 2 or "a nonlinear analysis does not run distributed" not in err or dest.exists():
            fail("mpirun, a nonlinear deck: exit %d (want 2), stderr `%s`" % (rc, err))
        print("refusals: a bad distributed_solver (mpirun and one process), a nonlinear deck")


if __name__ == "__main__":
    main()
