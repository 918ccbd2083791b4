#!/usr/bin/python3
"""The seed's full-size channel (cases/seed_channel) run for a few coupled steps at 1 and 2 ranks,
its measured costs, and the projected wall time of the whole 400 s run on many cores.

Runs cases/seed_channel/run.sh (the bed packed and settled once, at 1 rank) and then the coupled
flow for --blocks blocks of 'every' DEM steps at each rank count of --ranks, from the same bed.
From each run's log (log.flow) it takes the LIGGGHTS loop time, the fluid's own time and cells,
the coupling's time per interval, and the halo messages and bytes, and derives

  fluid     core-seconds per cell and fluid step (at the real grid: the pressure iterations of
            the real flow are in it),
  coupling  core-seconds per sphere and coupling interval (solid fraction, covered faces, forces),
  DEM       core-seconds per sphere and DEM step (the loop less fluid and coupling),
  halo      bytes and messages per fluid step and rank.

Projection to P cores (stated in the output, and in the report): the work of the 400 s run,
n_f = 400 s / (mean fluid step of the measured run) fluid steps (one per coupling interval),
n_d = 400 s / DEM step, is divided over P cores at the per-core speed measured at 1 rank, times
the parallel efficiency measured from 1 to 2 ranks (fluid and DEM apart; kept at P: the blocks
stay large, 380,000 cells per core at 64 cores); the fluid's halo exchange is added as
latency x messages + bytes / bandwidth per fluid step, the bytes per rank scaled from the
2-rank run by the ghost layer of the block a P-way split of the grid gives (the split with the
smallest surface), the messages by the number of split axes. Not modelled: the pressure
solver's coarse-grid latency (PFMG's coarsest levels), load imbalance of the DEM where the
gravel gathers, I/O. The seed took about 3 months on 64 cores (Xeon E7-8837, 2.67 GHz;
cases/seed_channel/README.md).

Also projected: the seed's stated lack, a mixture with fines (grains down to 10 mm, cells of
D_min/4 = 2.5 mm): cells x 64, fluid steps x 4 (the Courant limit), DEM steps x 4 (the
Rayleigh step scales with the smallest radius), the spheres counted from the grading.

Usage: project_cost.py [--movbed build/bin/movbed] [--work DIR] [--ranks 1 2] [--blocks 1]
       [--every 400] [--settle 0.3] [--skip-setup] [--cores 64 1024] [--bandwidth 5e9]
       [--latency 5e-6] [--zrange auto|'z_lo z_hi'] [--report FILE (default
       docs/benchmarks/seed_channel.md)]
"""
import argparse
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
T_SIM = 400.0     # s, the seed's run
SEED_DAYS = 91.0  # about 3 months on 64 cores
SHAPE_VOLUME = {"rod": 0.1133, "disc": 0.1799, "block": 0.3058, "irregular": 0.1555}  # D^3
SHAPE_SPHERES = {"rod": 5, "disc": 7, "block": 9, "irregular": 12}


def dem_step():
    """The DEM step of cases/seed_channel/materials.in (s)."""
    m = re.search(r"^variable\s+dt\s+index\s+([0-9.e+-]+)", open(os.path.join(HERE, "materials.in"))
                  .read(), re.M)
    return float(m.group(1))


def run_case(args, ranks, folder, skip_setup, bed_from=None):
    os.makedirs(os.path.join(folder, "post"), exist_ok=True)
    if bed_from:
        for name in ("bed.restart", os.path.join("post", "settle_clumps.txt")):
            shutil.copy(os.path.join(bed_from, name), os.path.join(folder, name))
    dt = dem_step()
    env = dict(os.environ, MOVBED=args.movbed, NP=str(ranks), SETTLE=str(args.settle),
               ZRANGE=args.zrange,
               EVERY=str(args.every), T="%.6g" % (args.blocks * args.every * dt), POST="0",
               SKIP_SETUP="1" if skip_setup else "0",
               FLOW_VARS="-var field_every 0 -var dump_every %d" % args.every)
    print("project_cost.py: %s at %d rank(s) -> %s" % (
        "the flow" if skip_setup else "set-up and flow", ranks, folder), flush=True)
    proc = subprocess.run([os.path.join(HERE, "run.sh"), folder], env=env)
    if proc.returncode != 0:
        sys.exit("project_cost.py: cases/seed_channel/run.sh failed at %d rank(s)" % ranks)
    return parse_log(os.path.join(folder, "log.flow"), ranks)


def parse_log(path, ranks):
    text = open(path).read()

    def find(pattern, what):
        m = re.findall(pattern, text)
        if not m:
            sys.exit("project_cost.py: no %s in %s" % (what, path))
        return m[-1]

    loop, procs, steps, atoms = find(r"Loop time of ([0-9.e+-]+) on (\d+) procs for (\d+) steps "
                                     r"with (\d+) atoms", "LIGGGHTS loop time")
    nx, ny, nz = find(r"fix movbed/fluid: (\d+) x (\d+) x (\d+) cells", "grid line")
    fsteps, fwall, messages, mbytes = find(
        r"fix movbed/fluid: (\d+) fluid steps, ([0-9.e+-]+) s in the fluid, .*halo (\d+) "
        r"messages, ([0-9.e+-]+) MB", "fluid timing line")
    intervals, sf, cf, spf = find(
        r"coupling, (\d+) intervals.*?: solid fraction ([0-9.e+-]+) ms, covered faces "
        r"([0-9.e+-]+) ms, sphere forces ([0-9.e+-]+) ms per interval", "coupling timing line")
    r = {"ranks": ranks, "loop": float(loop), "steps": int(steps), "spheres": int(atoms),
         "cells": int(nx) * int(ny) * int(nz), "grid": (int(nx), int(ny), int(nz)),
         "fluid_steps": int(fsteps), "fluid_wall": float(fwall), "messages": int(messages),
         "bytes": float(mbytes) * 1e6, "intervals": int(intervals),
         "coupling_wall": int(intervals) * (float(sf) + float(cf) + float(spf)) / 1e3}
    r["dem_wall"] = max(r["loop"] - r["fluid_wall"] - r["coupling_wall"], 0.0)
    return r


def best_split(p, grid):
    """The P-way block split (px, py, pz) of the grid with the smallest ghost surface."""
    best = None
    for px in range(1, p + 1):
        if p % px:
            continue
        for py in range(1, p // px + 1):
            if (p // px) % py:
                continue
            pz = p // px // py
            b = [grid[0] / px, grid[1] / py, grid[2] / pz]
            if min(b) < 4:
                continue
            surface = sum(2 * b[(a + 1) % 3] * b[(a + 2) % 3] for a, n in
                          enumerate((px, py, pz)) if n > 1)
            if best is None or surface < best[0]:
                best = (surface, (px, py, pz))
    return best


def fines_factors():
    """Spheres of the seed's mixture with fines against without (per unit bed volume): sizes
    10, 20, 40, 50, 70, 90, 120 mm, the fines (10 and 20 mm) 20 % of the mass."""
    def spheres(sizes, fractions):
        n = s = 0.0
        for d, f in zip(sizes, fractions):
            for shape, v in SHAPE_VOLUME.items():
                k = f / 4 / (v * (d / 1000.0) ** 3)
                n += k
                s += k * SHAPE_SPHERES[shape]
        return n, s
    n0, s0 = spheres([40, 50, 70, 90, 120], [0.2] * 5)
    n1, s1 = spheres([10, 20, 40, 50, 70, 90, 120], [0.1, 0.1] + [0.16] * 5)
    return n1 / n0, s1 / s0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--movbed", default=os.path.join(ROOT, "build", "bin", "movbed"))
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "cases", "seed_channel"))
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--blocks", type=int, default=1, help="blocks of 'every' DEM steps to run")
    ap.add_argument("--every", type=int, default=400,
                    help="DEM steps per block (split into intervals of one fluid step each)")
    ap.add_argument("--settle", type=float, default=0.3, help="s of settling for the bed")
    ap.add_argument("--skip-setup", action="store_true", help="reuse WORK/np1's bed")
    ap.add_argument("--zrange", default="", help="the fluid's z range (cases/channel ZRANGE: "
                    "auto or 'z_lo z_hi'; default the whole box)")
    ap.add_argument("--cores", type=int, nargs="+", default=[64, 1024])
    ap.add_argument("--bandwidth", type=float, default=5e9, help="B/s per rank")
    ap.add_argument("--latency", type=float, default=5e-6, help="s per message")
    ap.add_argument("--report", default=os.path.join(ROOT, "docs", "benchmarks",
                                                      "seed_channel.md"),
                    help="also write the tables to this Markdown file")
    args = ap.parse_args()
    args.movbed = os.path.abspath(args.movbed)
    runs = {}
    first = os.path.join(args.work, "np%d" % args.ranks[0])
    for k, ranks in enumerate(args.ranks):
        folder = os.path.join(args.work, "np%d" % ranks)
        skip = args.skip_setup or k > 0
        runs[ranks] = run_case(args, ranks, folder, skip, bed_from=first if k > 0 else None)
    base = runs[args.ranks[0]]
    p0 = base["ranks"]
    dt_dem = dem_step()
    dt_fluid = base["steps"] * dt_dem / max(base["fluid_steps"], 1)
    cells, spheres = base["cells"], base["spheres"]
    c_f = base["fluid_wall"] * p0 / (base["fluid_steps"] * cells)
    c_c = base["coupling_wall"] * p0 / (base["intervals"] * spheres)
    c_d = base["dem_wall"] * p0 / (base["steps"] * spheres)
    lines = ["# Seed channel: measured cost and projection",
             "",
             "Written by `cases/seed_channel/project_cost.py` (%d blocks of %d DEM steps per rank "
             "count). Grid %d x %d x %d = %d cells of 0.01 m, %d spheres.%s" % (
                 args.blocks, args.every, *base["grid"], cells, spheres,
                 " The fluid only where the water moves: fix movbed/fluid zrange (%s), the "
                 "layers of the 0.87 m box it keeps." % args.zrange if args.zrange else ""),
             "",
             "| ranks | loop (s) | fluid (s) | coupling (s) | DEM (s) | fluid steps | "
             "halo MB per fluid step |",
             "|---|---|---|---|---|---|---|"]
    for ranks in args.ranks:
        r = runs[ranks]
        lines.append("| %d | %.1f | %.1f | %.1f | %.1f | %d | %.3g |" % (
            ranks, r["loop"], r["fluid_wall"], r["coupling_wall"], r["dem_wall"],
            r["fluid_steps"], r["bytes"] / max(r["fluid_steps"], 1) / 1e6))
    lines += ["",
              "Per core (at %d rank): fluid %.3g us per cell-step, coupling %.3g us per sphere and "
              "interval, DEM %.3g ns per sphere-step; mean fluid step %.3g s (one per interval)."
              % (p0, c_f * 1e6, c_c * 1e6, c_d * 1e9, dt_fluid)]
    eff_f = eff_d = 1.0
    bytes_rank = messages_rank = 0.0
    if len(args.ranks) > 1:
        r2 = runs[args.ranks[1]]
        p2 = r2["ranks"]
        eff_f = (base["fluid_wall"] / base["fluid_steps"]) * p0 / (
            r2["fluid_wall"] / r2["fluid_steps"] * p2)
        eff_d = (base["dem_wall"] / base["steps"]) * p0 / (r2["dem_wall"] / r2["steps"] * p2)
        bytes_rank = r2["bytes"] / r2["fluid_steps"]       # rank 0's exchange per fluid step
        messages_rank = r2["messages"] / r2["fluid_steps"]
        split2 = best_split(p2, base["grid"])
        lines.append("Parallel efficiency from %d to %d ranks: fluid %.2f, DEM %.2f; rank 0 sends "
                     "and receives %.3g MB in %.0f messages per fluid step (split %s)."
                     % (p0, p2, eff_f, eff_d, bytes_rank / 1e6, messages_rank, split2[1]))
    n_f = T_SIM / dt_fluid
    n_d = T_SIM / dt_dem
    lines += ["",
              "Projection of the %g s run: %.3g fluid steps, %.3g DEM steps; network %.3g GB/s "
              "per rank, %.3g us per message." % (T_SIM, n_f, n_d, args.bandwidth / 1e9,
                                                  args.latency * 1e6),
              "",
              "| case | cores | fluid (h) | coupling (h) | DEM (h) | halo (h) | wall (days) | "
              "seed (days) |",
              "|---|---|---|---|---|---|---|---|"]

    def project(label, cores, cells_x, spheres_x, n_f_x, n_d_x):
        fluid = c_f * cells_x * n_f_x / (cores * eff_f)
        coupling = c_c * spheres_x * n_f_x / (cores * eff_f)
        dem = c_d * spheres_x * n_d_x / (cores * eff_d)
        halo = 0.0
        if bytes_rank > 0:
            grid = [g * round((cells_x / cells) ** (1 / 3.0)) for g in base["grid"]]
            s2 = best_split(runs[args.ranks[1]]["ranks"], base["grid"])
            sp = best_split(cores, grid)
            if sp:
                axes2 = sum(1 for n in s2[1] if n > 1)
                axes = sum(1 for n in sp[1] if n > 1)
                halo = n_f_x * (bytes_rank * sp[0] / s2[0] / args.bandwidth
                                + messages_rank * axes / max(axes2, 1) * args.latency)
        wall = fluid + coupling + dem + halo
        lines.append("| %s | %d | %.3g | %.3g | %.3g | %.3g | %.3g | %s |" % (
            label, cores, fluid / 3600, coupling / 3600, dem / 3600, halo / 3600, wall / 86400,
            "%.0f" % SEED_DAYS if cores == 64 and label == "seed" else "-"))

    for cores in args.cores:
        project("seed", cores, cells, spheres, n_f, n_d)
    clump_x, sphere_x = fines_factors()
    for cores in args.cores:
        project("fines", cores, cells * 64, spheres * sphere_x, n_f * 4, n_d * 4)
    lines += ["",
              "fines: grains down to 10 mm (10 and 20 mm at 10 %% of the mass each, the five "
              "seed sizes at 16 %%), cells of 2.5 mm (D_min/4): %.3g cells, %.3g spheres (x%.2f; "
              "clumps x%.2f), fluid and DEM steps x4." % (cells * 64, spheres * sphere_x,
                                                          sphere_x, clump_x),
              "Assumptions: per-core speed of this machine; parallel efficiency as measured "
              "from 1 to 2 ranks; halo by the ghost surface of the best split, at the stated "
              "bandwidth and latency; not modelled: PFMG's coarse-grid latency, DEM load "
              "imbalance, I/O."]
    text = "\n".join(lines)
    print(text)
    if args.report:
        with open(args.report, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
