#!/usr/bin/python3
"""Centre-line profiles of a lid-driven cavity run against Ghia, Ghia & Shin (1982).

Usage: cavity_centerlines.py FIELDS.h5 RE [--out DIR] [--plot]
Reads the last field file of cases/cavity, writes DIR/centerline_u.csv (y,u on x = 0.5) and
DIR/centerline_v.csv (x,v on y = 0.5), prints the largest |u - u_Ghia| at the tabulated points
(u interpolated linearly between cell centres) and with --plot writes DIR/centerlines.png.
"""
import argparse
import os

import h5py
import numpy as np

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "reference",
                         "ghia1982_centerline_u.csv")


def centre_lines(path):
    with h5py.File(path, "r") as f:
        u = f["u"][0, :, :]  # (ny, nx) of the one-cell-thick layer
        v = f["v"][0, :, :]
    ny, nx = u.shape
    # x = 0.5 and y = 0.5 are cell faces for even N: mean of the two neighbouring columns/rows
    def mid(a, axis, n):
        if n % 2:
            return a.take(n // 2, axis)
        return 0.5 * (a.take(n // 2 - 1, axis) + a.take(n // 2, axis))
    y = (np.arange(ny) + 0.5) / ny
    x = (np.arange(nx) + 0.5) / nx
    # walls: u = 0 at y = 0, the lid u = 1 at y = 1; v = 0 at both side walls
    yu = np.concatenate(([0.0], y, [1.0]))
    uu = np.concatenate(([0.0], mid(u, 1, nx), [1.0]))
    xv = np.concatenate(([0.0], x, [1.0]))
    vv = np.concatenate(([0.0], mid(v, 0, ny), [0.0]))
    return yu, uu, xv, vv


def reference(re):
    rows = [l for l in open(REFERENCE) if not l.startswith("#")]
    data = np.genfromtxt(rows, delimiter=",", names=True)
    key = {100: "u_re100", 1000: "u_re1000"}.get(int(re))
    return (data["y"], data[key]) if key else (None, None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fields")
    ap.add_argument("re", type=float)
    ap.add_argument("--out", default=".")
    ap.add_argument("--plot", action="store_true")
    a = ap.parse_args()
    yu, uu, xv, vv = centre_lines(a.fields)
    np.savetxt(os.path.join(a.out, "centerline_u.csv"), np.c_[yu, uu], delimiter=",",
               header="y,u", comments="")
    np.savetxt(os.path.join(a.out, "centerline_v.csv"), np.c_[xv, vv], delimiter=",",
               header="x,v", comments="")
    yr, ur = reference(a.re)
    if yr is not None:
        err = np.abs(np.interp(yr, yu, uu) - ur)
        print("cavity Re %g N %d: max |u - u_Ghia| = %.4f U_lid (at y = %.4f), mean %.4f"
              % (a.re, len(yu) - 2, err.max(), yr[err.argmax()], err.mean()))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.5))
        left.plot(uu, yu, "-", label="movbed")
        if yr is not None:
            left.plot(ur, yr, "o", mfc="none", label="Ghia et al. 1982")
        left.set_xlabel("u / U_lid on x = 0.5")
        left.set_ylabel("y")
        left.legend()
        right.plot(xv, vv, "-", label="movbed")
        right.set_xlabel("x")
        right.set_ylabel("v / U_lid on y = 0.5")
        right.legend()
        fig.suptitle("Lid-driven cavity, Re = %g, %d x %d cells" % (a.re, len(yu) - 2, len(yu) - 2))
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "centerlines.png"), dpi=110)


if __name__ == "__main__":
    main()
