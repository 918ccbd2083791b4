#!/usr/bin/python3
"""Front position of the interFoam dam break written by interfoam.sh.

Reads every time directory of OUTDIR (ASCII alpha.water), takes the bottom row of cells (j = 0)
of the N x N single-block mesh and writes OUTDIR/front.csv with T = t sqrt(2 g / a) and
Z = x_front / a (a = 0.1461 m, g = 9.81 m/s^2). x_front is the sum of alpha * dx over the
bottom row: the water volume of that row per unit depth and height, which equals the front
position while the water layer on the floor is contiguous from the left wall.
With --mm it also prints the mean relative deviation from the Martin & Moyce (1952) n^2 = 2
data, with and without the 0.175 T offset, as tools/dam_break_front.py computes it for movbed.
Usage: interfoam_front.py OUTDIR [--mm]
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import dam_break_front  # noqa: E402  (Martin & Moyce data and the deviation measure)

A, G, L = 0.1461, 9.81, 0.584  # column width, gravity, tank width (m)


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
        d1, n1 = dam_break_front.deviation(T, Z, 0.175)
        d0, n0 = dam_break_front.deviation(T, Z, 0.0)
        print(f"Martin & Moyce mean relative deviation: {100 * d1:.2f} % (T + 0.175, {n1} "
              f"points), {100 * d0:.2f} % (no offset, {n0} points)")


if __name__ == "__main__":
    main()
