#!/usr/bin/python3
"""Surge front of a dam-break run against Martin & Moyce (1952), n^2 = 2.

Usage: dam_break_front.py PREFIX [--a 0.1461] [--g 9.81] [--offset 0.175] [--out front.csv]
       dam_break_front.py --plot OUT.png FRONT.csv ...   (fronts against the experiment)
Reads PREFIX_*.h5 (fix movbed/fluid output, x-z plane, tank 4a wide). The front is
x = sum_i f_i dx over the bottom row of cells (equal to the front position for a contiguous layer
on the floor; the definition used for interFoam in bench/fluid_vs_openfoam).
Writes T,Z (Z = x/a, T = t sqrt(2g/a)) and prints the mean relative deviation |Z - Z_MM| / Z_MM
over the measured points; --offset adds that much to the simulated T first (the usual 0.175 for
the gate-removal time of the experiment), and the deviation is printed with and without it.
It also prints the interface width of the last field, in cells: the number of cells with
0.05 < f < 0.95 over the interface length (sum of |grad f| dx dz) in cells.
"""
import argparse
import glob
import os

import h5py
import numpy as np

REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "reference",
                         "martin_moyce1952_front.csv")


def reference():
    rows = [l for l in open(REFERENCE) if not l.startswith("#")]
    data = np.genfromtxt(rows, delimiter=",", names=True)
    return data["T"], data["Z"]


def front_history(prefix, a, g):
    times, fronts = [], []
    for path in sorted(glob.glob(prefix + "_*.h5")):
        with h5py.File(path, "r") as f:
            field = f["f"][:]
            t = float(f.attrs["time"])
        # quasi-2-D: the bottom row is the lowest z layer (shape nz, ny, nx)
        nx = field.shape[2]
        dx = 4.0 * a / nx
        bottom = field[0, 0, :]
        times.append(t * np.sqrt(2.0 * g / a))
        fronts.append(bottom.sum() * dx / a)
    return np.array(times), np.array(fronts)


def deviation(T, Z, offset):
    tr, zr = reference()
    Ts = T + offset
    use = (tr >= Ts[0]) & (tr <= Ts[-1]) & (tr > 0)
    zs = np.interp(tr[use], Ts, Z)
    return np.mean(np.abs(zs - zr[use]) / zr[use]), int(use.sum())


def interface_width(prefix):
    """Mean number of cells across the interface in the last field file of PREFIX."""
    path = sorted(glob.glob(prefix + "_*.h5"))[-1]
    with h5py.File(path, "r") as f:
        field = f["f"][:, 0, :]
    gz, gx = np.gradient(field)
    length_cells = np.sum(np.hypot(gx, gz))
    mixed = np.count_nonzero((field > 0.05) & (field < 0.95))
    return mixed / max(length_cells, 1e-30)


def plot(out, fronts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    tr, zr = reference()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(tr, zr, "ko", mfc="none", label="Martin & Moyce (1952)")
    for path in fronts:
        data = np.genfromtxt(path, delimiter=",", names=True)
        name = os.path.basename(os.path.dirname(os.path.abspath(path)))
        ax.plot(data["T"] + 0.175, data["Z"], "-", label="%s (T + 0.175)" % name)
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x/a")
    ax.set_xlim(0, 3.2)
    ax.set_ylim(1, 4)
    ax.legend()
    ax.set_title("Dam break, n^2 = 2: surge front")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefix", nargs="*")
    ap.add_argument("--plot", metavar="PNG")
    ap.add_argument("--a", type=float, default=0.1461)
    ap.add_argument("--g", type=float, default=9.81)
    ap.add_argument("--offset", type=float, default=0.175)
    ap.add_argument("--out", default="front.csv")
    a = ap.parse_args()
    if a.plot:
        plot(a.plot, a.prefix)
        return
    if len(a.prefix) != 1:
        raise SystemExit("dam_break_front: give one PREFIX (or --plot PNG FRONT.csv ...)")
    a.prefix = a.prefix[0]
    T, Z = front_history(a.prefix, a.a, a.g)
    if len(T) < 2:
        raise SystemExit("dam_break_front: fewer than two field files match %s_*.h5" % a.prefix)
    np.savetxt(a.out, np.c_[T, Z], delimiter=",", header="T,Z", comments="", fmt="%.6f")
    d0, n0 = deviation(T, Z, 0.0)
    d1, n1 = deviation(T, Z, a.offset)
    print("dam_break %s: mean front deviation %.2f %% (T offset %.3f, %d points), %.2f %% "
          "(no offset, %d points); interface %.2f cells wide"
          % (a.prefix, 100 * d1, a.offset, n1, 100 * d0, n0, interface_width(a.prefix)))


if __name__ == "__main__":
    main()
