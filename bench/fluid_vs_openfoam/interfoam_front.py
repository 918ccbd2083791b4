#!/usr/bin/python3
"""Front position of the interFoam dam break written by interfoam.sh.

Reads every time directory of OUTDIR (ASCII alpha.water), takes the bottom row of cells (j = 0)
of the N x N single-block mesh and writes OUTDIR/front.csv with T = t sqrt(2 g / a) and
Z = x_front / a (a = 0.1461 m, g = 9.81 m/s^2). x_front is the sum of alpha * dx over the
bottom row: the water volume of that row per unit depth and height, which equals the front
position while the water layer on the floor is contiguous from the left wall.
With --mm it also prints the mean relative deviation |Zsim - Zref| / Zref from the Martin &
Moyce (1952) n^2 = 2 data, over the data points inside the simulated time range.
Usage: interfoam_front.py OUTDIR [--mm]
"""
import os
import sys

import numpy as np

A, G, L = 0.1461, 9.81, 0.584  # column width, gravity, tank width (m)
MM_T = [0, 0.41, 0.84, 1.19, 1.43, 1.63, 1.82, 1.97, 2.20, 2.32, 2.50, 2.64, 2.82, 2.96]
MM_Z = [1, 1.11, 1.23, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67]


def internal_field(path, ncomp=1):
    """internalField of an ASCII OpenFOAM field file (uniform or nonuniform List)."""
    text = open(path).read()
    rest = text.split("internalField", 1)[1]
    rest = rest.lstrip()
    if rest.startswith("uniform"):
        return None, rest[len("uniform"):].split(";", 1)[0].strip()
    body = rest.split("(", 1)[1]
    count = int(rest.split(">", 1)[1].split("(", 1)[0])
    if ncomp == 1:
        values = np.array(body.split(")", 1)[0].split(), dtype=float)
    else:
        values = np.array(body.split("\n)", 1)[0].replace("(", " ").replace(")", " ").split(),
                          dtype=float).reshape(-1, ncomp)
    assert len(values) == count, path
    return values, None


def time_dirs(out):
    times = []
    for name in os.listdir(out):
        try:
            t = float(name)
        except ValueError:
            continue
        if os.path.isfile(os.path.join(out, name, "alpha.water")):
            times.append((t, name))
    return sorted(times)


def front(out):
    """(T, Z) arrays for every written time of OUTDIR."""
    T, Z, n = [], [], None
    for t, name in time_dirs(out):
        alpha, uniform = internal_field(os.path.join(out, name, "alpha.water"))
        if alpha is None:
            continue
        if n is None:
            n = int(round(np.sqrt(len(alpha))))
            assert n * n == len(alpha), "mesh is not N x N"
            check_order(out, n)
        bottom = alpha[:n]  # cell index i + N*j, x fastest: row j = 0 is the first N cells
        T.append(t * np.sqrt(2 * G / A))
        Z.append(bottom.sum() * (L / n) / A)
    return np.array(T), np.array(Z)


def check_order(out, n):
    """Checks the i + N*j cell order against 0/C of writeCellCentres, where written."""
    path = os.path.join(out, "0", "C")
    if not os.path.isfile(path):
        return
    c, _ = internal_field(path, ncomp=3)
    x = (np.arange(n) + 0.5) * L / n
    xs, ys = np.meshgrid(x, x)  # ys[j, i], xs[j, i]: flattened row-major = i + N*j
    assert np.allclose(c[:, 0], xs.ravel(), atol=1e-9) and \
        np.allclose(c[:, 1], ys.ravel(), atol=1e-9), \
        "cell centres are not in i + N*j order"


def mm_deviation(T, Z):
    """Mean |Zsim - Zref| / Zref at the Martin & Moyce points with T inside the run."""
    tref, zref = np.array(MM_T), np.array(MM_Z)
    keep = (tref <= T[-1]) & (zref <= 3.67)
    zsim = np.interp(tref[keep], T, Z)
    return np.mean(np.abs(zsim - zref[keep]) / zref[keep]), int(keep.sum())


def main():
    args = [a for a in sys.argv[1:] if a != "--mm"]
    if len(args) != 1:
        sys.exit(__doc__)
    out = args[0]
    T, Z = front(out)
    with open(os.path.join(out, "front.csv"), "w") as f:
        f.write("T,Z\n")
        for t, z in zip(T, Z):
            f.write(f"{t:.5f},{z:.5f}\n")
    print(f"interfoam_front.py: {out}/front.csv ({len(T)} times)")
    if "--mm" in sys.argv[1:]:
        dev, npts = mm_deviation(T, Z)
        print(f"Martin & Moyce mean relative deviation: {dev:.4f} over {npts} points")


if __name__ == "__main__":
    main()
