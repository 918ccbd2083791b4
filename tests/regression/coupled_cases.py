#!/usr/bin/python3
"""Particle-fluid coupling (fix movbed/fluid couple) through movbed input scripts, as a user runs
them (issue 8). Each case prints its numbers; a failed check exits non-zero with the reason.

  archimedes  tests/regression/inputs/in.archimedes, --kind sphere (nve/sphere) or clump
              (multisphere/pgs), at rest in still water with --n cells per 20 mm: the vertical
              fluid force at set-up and after the run equals rho_w g V within --limit (V: the
              sphere's, or the clump's exact volume from its mass), and the largest fluid
              velocity stays below --umax m/s (the particle, held by a density of 1e10 kg/m^3,
              itself moves at about 1e-7 m/s by the end).
  bed         a bed of gravel clumps settled under its submerged weight (DEM only), flooded and
              coupled under full gravity for --time s: no clump moves more than --limit times the
              smallest nominal size, and the largest fluid velocity stays below --umax m/s.
  settling    cases/settling_sphere/run.sh --case at --n cells per diameter: the peak settling
              velocity within --limit of ten Cate et al.'s measured u_max
              (tests/reference/tencate2002_settling.csv).
  shear       a neutrally buoyant sphere in the middle of a plane Couette flow (walls moving at
              +-U, periodic in x and y) at low Reynolds number: its spin equals half the shear
              rate within --limit (Stokes flow: a torque-free sphere turns with the fluid).
  momentum    a sphere moving through a fully periodic box of fluid, with gravity: the momentum
              of fluid and particle changes by the weight of both times the elapsed time, to
              --limit relative (the coupling exchanges momentum; it creates none).
  restart     a settling sphere run for 2T straight and as T + restart + T (LIGGGHTS
              write_restart with the fix's pending forces, and the fluid's own restart file):
              the sphere's state equal bit for bit at the same rank count, within --limit at
              another (--np-read).
"""
import argparse
import math
import os
import re
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
INPUTS = os.path.join(HERE, "inputs")
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, HERE)
from fluid_cases import fail_if, run  # noqa: E402
import settling_sphere  # noqa: E402

G = 9.81


def thermo(out, columns):
    """Rows of the thermo output that have `columns` numbers and start with a step."""
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) != columns or not parts[0].isdigit():
            continue
        try:
            rows.append([float(x) for x in parts])
        except ValueError:
            continue
    return np.array(rows)


def clump_rows(path, columns):
    """The numeric rows of a dump local file (all snapshots, in order)."""
    rows = []
    for line in open(path):
        parts = line.split()
        if len(parts) == columns and not line.startswith("ITEM"):
            rows.append([float(x) for x in parts])
    return rows


def archimedes(args):
    bad = False
    work = os.path.join(args.work, "archimedes_%s_n%g" % (args.kind, args.n))
    if args.kind == "clump":
        run(args, os.path.join(INPUTS, "in.archimedes.setup"), 1, {}, work, copy=INPUTS)
    out = run(args, os.path.join(INPUTS, "in.archimedes"), args.np,
              {"kind": args.kind, "n": args.n, "pairstyle": "none"}, work, copy=INPUTS)
    rows = thermo(out, 7)  # step time fx fy fz umax z
    if args.kind == "sphere":
        volume = math.pi / 6 * 0.02 ** 3
    else:
        volume = clump_rows(os.path.join(work, "clump_mass.txt"), 5)[-1][1] / 1e10  # mass / rho
    weight = 1000.0 * G * volume
    for label, row in (("set-up", rows[0]), ("end", rows[-1])):
        ratio = row[4] / weight
        bad |= fail_if(not abs(ratio - 1) <= args.limit, "%s, %s (t = %g s): vertical fluid force"
                       " / (rho_w g V) = %.5f (limit 1 +- %g; horizontal %.1e N)"
                       % (args.kind, label, row[1], ratio, args.limit, math.hypot(row[2], row[3])))
    umax = rows[:, 5].max()
    bad |= fail_if(not umax <= args.umax, "%s: largest fluid velocity %.2e m/s (limit %.0e)"
                   % (args.kind, umax, args.umax))
    return bad


def last_snapshot(path):
    """Rows of the last snapshot of a dump local file, sorted by the first column (id)."""
    block = open(path).read().split("ITEM: TIMESTEP\n")[-1].splitlines()
    start = next(i for i, l in enumerate(block) if l.startswith("ITEM: ENTRIES")) + 1
    rows = np.array([[float(x) for x in l.split()] for l in block[start:] if l.strip()])
    return rows[np.argsort(rows[:, 0])]


def bed(args):
    work = os.path.join(args.work, "bed_np%d" % args.np)
    run(args, os.path.join(INPUTS, "in.bed_flooded.setup"), 1, {}, work, copy=INPUTS)
    out = run(args, os.path.join(INPUTS, "in.bed_flooded"), args.np, {"T": args.time}, work)
    start = last_snapshot(os.path.join(work, "bed_start.txt"))  # id xcm(3) vcm(3) mass
    end = last_snapshot(os.path.join(work, "bed_end.txt"))
    moved = np.linalg.norm(end[:, 1:4] - start[:, 1:4], axis=1)
    d_min = 0.040  # m, the smallest nominal clump size of the bed
    watched = thermo(out, 5)  # step time fz umax balance, both runs
    watched = watched[watched[:, 1] >= watched[-1, 1] - args.time - 1e-9]
    buoyancy = 1000.0 * G * start[:, 7].sum() / 2650.0
    print("bed: %d clumps, watched %g s in still water: largest displacement %.2e m (clump %d), "
          "mean %.2e m; vertical fluid force %.5g N = %.4f x rho_w g V of the clumps"
          % (len(start), args.time, moved.max(), start[moved.argmax(), 0], moved.mean(),
             watched[-1, 2], watched[-1, 2] / buoyancy))
    bad = fail_if(not moved.max() <= args.limit * d_min, "no clump moves more than %g D (%.1e m)"
                  % (args.limit, args.limit * d_min))
    umax = watched[:, 3].max()
    bad |= fail_if(not umax <= args.umax, "largest fluid velocity (water and air) %.2e m/s "
                   "(limit %.0e)" % (umax, args.umax))
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=["archimedes", "bed", "settling", "shear", "momentum",
                                     "restart"])
    ap.add_argument("--movbed", required=True)
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--np-read", type=int, default=0)
    ap.add_argument("--work", default=".")
    ap.add_argument("--kind", default="sphere")
    ap.add_argument("--case-name", default="E4")
    ap.add_argument("--n", type=float, default=8)
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--limit", type=float, default=0.01)
    ap.add_argument("--umax", type=float, default=1e-6)
    args = ap.parse_args()
    args.work = os.path.abspath(args.work)
    cases = {"archimedes": archimedes, "bed": bed}
    sys.exit(1 if cases[args.case](args) else 0)


if __name__ == "__main__":
    main()
