#!/usr/bin/env python3
"""Reads lsma's VTU files back with VTK itself (python3-vtk9) and checks every array.

Usage: vtu_readback.py DIR TOL [float32|float64]

DIR holds lattice.vtu and springs.vtu (output/vtu_writer.hpp) and expected.json, the
solver's arrays the files were written from (tests/output/test_vtu_readback.cpp). The arrays
the solver holds (positions, displacements, rotations, velocities, masses, spring forces) are
compared with the file's; the fields the writer derives are formed here again, independently
(numpy): each triangle's Biot strain U - I from the polar decomposition of its deformation
gradient (U = sqrt(F^T F), from its eigenvalues), the plane stress or strain Hooke's law, the
damage 1 - weight and its mean over a point's triangles, the springs' strains (d_j - d_i).n / L0
and (d_j - d_i).s / L0 - (phi_i + phi_j) / 2. Each array must match to TOL relative to its
largest magnitude, and the files must hold no array besides these. With a precision
(binary files), every floating-point array must have that type, and a float32 file's values
may also differ by its rounding: |got - expected| <= 2^-24 |expected| + TOL max|expected|
+ 2^-150 element by element. A float has a 24-bit significand, so rounding a double to the
nearest float errs by at most half a unit in its last place, 2^-24 relative; below 2^-126
the floats are subnormal, spaced 2^-149 apart (half of it absolute); TOL max|expected| is
the float64 allowance for the script's own formation of the derived fields. Truncating
instead of rounding errs by up to 2^-23 relative and fails.
Exit 0 when everything matches; 1 with one line per mismatch.
"""
import json
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

problems = []


def read(path):
    log = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(log)
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0 or "ERROR" in log.GetOutput():
        problems.append(f"{path}: VTK could not read it: {log.GetOutput().strip()}")
    return reader.GetOutput()


def arrays(data):
    return {data.GetArrayName(k): vtk_to_numpy(data.GetArray(k)) for k in range(data.GetNumberOfArrays())}


precision = None  # "float32" or "float64": the floating-point arrays' type in the file


def check(where, name, got, expected, tol, floating=True):
    if floating and precision is not None and got.dtype != np.dtype(precision):
        problems.append(f"{where} {name}: type {got.dtype}, expected {precision}")
    expected = np.asarray(expected, dtype=float)
    got = np.asarray(got, dtype=float)
    if got.shape != expected.shape:
        problems.append(f"{where} {name}: shape {got.shape}, expected {expected.shape}")
        return
    if not expected.size:
        return
    scale = max(np.max(np.abs(expected)), 1e-300)
    if floating and precision == "float32":
        bound = 2.0**-24 * np.abs(expected) + tol * scale + 2.0**-150
        excess = np.max(np.abs(got - expected) / bound)
        if not excess <= 1:
            problems.append(f"{where} {name}: error {excess:.3e} times the float32 bound")
        return
    err = np.max(np.abs(got - expected)) / scale
    if not err <= tol:
        problems.append(f"{where} {name}: relative error {err:.3e} > {tol:g}")


def check_arrays(where, got, expected, tol):
    if set(got) != set(expected):
        problems.append(f"{where}: arrays {sorted(got)}, expected {sorted(expected)}")
    for name, value in expected.items():
        if name in got:
            check(where, name, got[name], value, tol)


def planar(a, b):
    return np.column_stack([a, b, np.zeros(len(a))])


def main():
    global precision
    folder, tol = sys.argv[1], float(sys.argv[2])
    precision = sys.argv[3] if len(sys.argv) > 3 else None
    with open(f"{folder}/expected.json") as f:
        x = json.load(f)
    X, Y = np.array(x["x0"]), np.array(x["y0"])
    u, v, phi = np.array(x["u"]), np.array(x["v"]), np.array(x["phi"])
    n = len(X)
    tri = np.array(x["triangles"], dtype=int)
    w = np.array(x["weight"])

    # The triangles: Biot strain, Hooke's law, damage.
    strain = np.zeros((len(tri), 9))
    stress = np.zeros((len(tri), 9))
    E, nu, plane_strain = x["E"], x["nu"], x["plane_strain"]
    for e, t in enumerate(tri):
        A = np.array([[X[t[1]] - X[t[0]], X[t[2]] - X[t[0]]], [Y[t[1]] - Y[t[0]], Y[t[2]] - Y[t[0]]]])
        Du = np.array([[u[t[1]] - u[t[0]], u[t[2]] - u[t[0]]], [v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]]])
        F = np.eye(2) + Du @ np.linalg.inv(A)
        lam, V = np.linalg.eigh(F.T @ F)
        U = V @ np.diag(np.sqrt(lam)) @ V.T
        eps = U - np.eye(2)
        exx, eyy, exy = eps[0, 0], eps[1, 1], 0.5 * (eps[0, 1] + eps[1, 0])
        if plane_strain:
            lame = E * nu / ((1 + nu) * (1 - 2 * nu))
            mu = E / (2 * (1 + nu))
            sxx, syy = lame * (exx + eyy) + 2 * mu * exx, lame * (exx + eyy) + 2 * mu * eyy
            szz, ezz = nu * (sxx + syy), 0.0
        else:
            sxx, syy = E / (1 - nu**2) * (exx + nu * eyy), E / (1 - nu**2) * (eyy + nu * exx)
            szz, ezz = 0.0, -nu / (1 - nu) * (exx + eyy)
        sxy = E / (1 + nu) * exy
        strain[e] = [exx, exy, 0, exy, eyy, 0, 0, 0, ezz]
        stress[e] = w[e] * np.array([sxx, sxy, 0, sxy, syy, 0, 0, 0, szz])
    damage = 1 - w
    point_sum, point_count = np.zeros(n), np.zeros(n)
    for e, t in enumerate(tri):
        point_sum[t] += damage[e]
        point_count[t] += 1
    point_damage = np.where(point_count > 0, point_sum / np.maximum(point_count, 1), 0.0)

    grid = read(f"{folder}/lattice.vtu")
    where = "lattice.vtu"
    check(where, "points", vtk_to_numpy(grid.GetPoints().GetData()), planar(X, Y), tol)
    check(where, "connectivity", vtk_to_numpy(grid.GetCells().GetConnectivityArray()), tri.ravel(), 0, False)
    check(where, "types", vtk_to_numpy(grid.GetCellTypesArray()), np.full(len(tri), 5), 0, False)
    check_arrays(where + " points", arrays(grid.GetPointData()), {
        "displacement": planar(u, v),
        "rotation": phi,
        "velocity": planar(x["vu"], x["vv"]),
        "angular_velocity": x["vphi"],
        "damage_fraction": point_damage,
        "mass": x["mass"],
    }, tol)
    check_arrays(where + " cells", arrays(grid.GetCellData()), {
        "strain": strain,
        "stress": stress,
        "damage": damage,
    }, tol)

    # The springs: their strains in their own frames, forces as the solver gave them.
    i, j = np.array(x["spring_i"], dtype=int), np.array(x["spring_j"], dtype=int)
    L0 = np.hypot(X[j] - X[i], Y[j] - Y[i])
    nx, ny = (X[j] - X[i]) / L0, (Y[j] - Y[i]) / L0
    du, dv = u[j] - u[i], v[j] - v[i]
    broken = np.array(x["broken"], dtype=float)
    spring_damage = np.where(broken > 0, 1.0, 1.0 - np.array(x["frame_weight"]))
    grid = read(f"{folder}/springs.vtu")
    where = "springs.vtu"
    check(where, "points", vtk_to_numpy(grid.GetPoints().GetData()), planar(X, Y), tol)
    check(where, "connectivity", vtk_to_numpy(grid.GetCells().GetConnectivityArray()),
          np.column_stack([i, j]).ravel(), 0, False)
    check(where, "types", vtk_to_numpy(grid.GetCellTypesArray()), np.full(len(i), 3), 0, False)
    check_arrays(where + " points", arrays(grid.GetPointData()), {
        "displacement": planar(u, v),
        "rotation": phi,
    }, tol)
    check_arrays(where + " cells", arrays(grid.GetCellData()), {
        "normal_strain": (du * nx + dv * ny) / L0,
        "shear_strain": (-du * ny + dv * nx) / L0 - 0.5 * (phi[i] + phi[j]),
        "normal_force": x["normal_force"],
        "shear_force": x["shear_force"],
        "moment_i": x["moment_i"],
        "broken": broken,
        "damage": spring_damage,
    }, tol)

    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
