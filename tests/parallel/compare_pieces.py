#!/usr/bin/env python3
"""Compares a distributed run's frames in pieces with one process's frames, through VTK's own
readers (python3-vtk9).

Usage: compare_pieces.py ONE_DIR MPI_DIR

ONE_DIR holds one process's output (lattice.pvd / springs.pvd with frames/*.vtu, or the final
lattice.vtu and springs.vtu), MPI_DIR the output of `mpirun -np N lsma run` of the same deck:
the same series, each frame a .pvtu with N pieces (parallel/distributed_run.hpp; a
continuation on another number of ranks, docs/parallel.md, may hold one process's .vtu or
pieces of another count for the frames before its checkpoint). For every frame the .pvd must
list the .pvtu (or .vtu) at the same time; read with vtkXMLPUnstructuredGridReader,
its pieces must hold every cell of the one-process frame exactly once (cells are matched by
their corners' reference positions), with the same cell data, and every point the pieces hold
(a point on the cut is in several) must carry the one-process point's data. Values are compared
exactly: both sides were written from the same doubles.
Exit 0 when everything matches; 1 with one line per mismatch.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader

problems = []


def read(path):
    reader = (vtkXMLPUnstructuredGridReader if path.suffix == ".pvtu"
              else vtkXMLUnstructuredGridReader)()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0 and grid.GetNumberOfPoints() == 0:
        problems.append(f"{path}: VTK read nothing")
    return grid


def arrays(data):
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}


def keyed(grid):
    """Cells by their corners' positions, points by position: {key: row}."""
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    off = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    cells = {}
    for c in range(len(off) - 1):
        key = tuple(sorted(tuple(pts[p]) for p in conn[off[c]:off[c + 1]]))
        if key in cells:
            problems.append(f"cell at {key[0]}: twice")
        cells[key] = c
    return pts, cells


def compare(one_path, mpi_path):
    a, b = read(one_path), read(mpi_path)
    pa, ca = keyed(a)
    pb, cb = keyed(b)
    if set(ca) != set(cb):
        problems.append(f"{mpi_path}: {len(cb)} cells, one process {len(ca)}; "
                        f"{len(set(ca) - set(cb))} missing, {len(set(cb) - set(ca))} extra")
        return
    order = np.array([cb[key] for key in ca])  # b's cell for each of a's, in a's order
    da, db = arrays(a.GetCellData()), arrays(b.GetCellData())
    if set(da) != set(db):
        problems.append(f"{mpi_path}: cell arrays {sorted(db)}, one process {sorted(da)}")
    for name in da.keys() & db.keys():
        if not np.array_equal(da[name], db[name][order]):
            problems.append(f"{mpi_path}: cell array {name} differs")
    index = {tuple(p): k for k, p in enumerate(pa)}
    where = np.array([index.get(tuple(p), -1) for p in pb])
    if (where < 0).any():
        problems.append(f"{mpi_path}: {int((where < 0).sum())} points one process lacks")
        return
    if len(set(where)) != len(pa):
        problems.append(f"{mpi_path}: the pieces hold {len(set(where))} of {len(pa)} points")
    da, db = arrays(a.GetPointData()), arrays(b.GetPointData())
    if set(da) != set(db):
        problems.append(f"{mpi_path}: point arrays {sorted(db)}, one process {sorted(da)}")
    for name in da.keys() & db.keys():
        if not np.array_equal(da[name][where], db[name]):
            problems.append(f"{mpi_path}: point array {name} differs")


def series(pvd):
    return [(d.get("timestep"), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]


def main():
    one, mpi = Path(sys.argv[1]), Path(sys.argv[2])
    checked = 0
    for kind in ("lattice", "springs"):
        if (one / f"{kind}.pvd").exists():
            sa, sb = series(one / f"{kind}.pvd"), series(mpi / f"{kind}.pvd")
            if [t for t, _ in sa] != [t for t, _ in sb]:
                problems.append(f"{kind}.pvd: the times differ")
            for (_, fa), (_, fb) in zip(sa, sb):
                # A continuation on another rank count keeps the frames written before its
                # checkpoint in their form: a .vtu of one process among the .pvtu is read as is.
                if Path(fb).suffix not in (".pvtu", ".vtu") or Path(fb).stem != Path(fa).stem:
                    problems.append(f"{kind}.pvd lists {fb} for {fa}")
                    continue
                compare(one / fa, mpi / fb)
                checked += 1
        elif (one / f"{kind}.vtu").exists():
            compare(one / f"{kind}.vtu", mpi / f"{kind}.pvtu")
            checked += 1
    if checked == 0:
        problems.append(f"{one}: no frame to compare")
    for p in problems:
        print(p)
    print(f"compare_pieces: {checked} frames, {len(problems)} mismatches")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
