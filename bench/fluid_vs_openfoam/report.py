#!/usr/bin/python3
"""Table of bench/fluid_vs_openfoam/run.sh: movbed's fluid against interFoam, speed and error.

Usage: report.py WORK --cells N --time T --cfl C --box 32 64 128 [--markdown FILE]
Speed: wall time of each whole run (process start to end, output included), fluid steps and
time per cell-step (interFoam: ExecutionTime / (cells x steps), as DESIGN.md defines it; movbed:
its own fluid time per cell-step from the run summary). Error: mean relative front deviation
against Martin & Moyce (1952) with the simulated T shifted by 0.175 (gate removal) and without.
The last line is `speedup_vs_interfoam: X`, X = interFoam wall / the wall of the fastest movbed run
whose front deviation is at or below interFoam's on both measures (the issue's "at equal or
better error"); if none is, the THINC run's ratio, marked as not at equal error.
"""
import argparse
import os
import re
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
import dam_break_front  # noqa: E402


def summary(path):
    out = {}
    for line in open(path):
        k, v = line.split()
        out[k] = float(v)
    return out


def movbed_summary(stdout):
    text = open(stdout).read()
    m = re.search(r"fix movbed/fluid: (\d+) fluid steps, (\S+) s in the fluid, (\S+) us per "
                  r"cell-step; shares: (.*?); halo", text)
    if not m:
        raise SystemExit("report.py: no run summary in %s" % stdout)
    shares = dict((k.strip(), float(v)) for k, v in re.findall(r"([a-z ]+) ([0-9.]+)%", m.group(4)))
    return {"steps": int(m.group(1)), "fluid_s": float(m.group(2)),
            "us_per_cell_step": float(m.group(3)), "shares": shares}


def deviations(front_csv):
    data = np.genfromtxt(front_csv, delimiter=",", names=True)
    d1, _ = dam_break_front.deviation(data["T"], data["Z"], 0.175)
    d0, _ = dam_break_front.deviation(data["T"], data["Z"], 0.0)
    return d1, d0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work")
    ap.add_argument("--cells", type=int, required=True)
    ap.add_argument("--time", type=float, required=True)
    ap.add_argument("--cfl", type=float, required=True)
    ap.add_argument("--box", type=int, nargs="*", default=[])
    ap.add_argument("--markdown")
    a = ap.parse_args()
    w = a.work
    lines = []
    emit = lambda s="": (print(s), lines.append(s))  # noqa: E731

    foam = summary(os.path.join(w, "interfoam", "summary.txt"))
    rows = [("interFoam (OpenFOAM 1912, MULES)", foam["wall_s"], int(foam["steps"]),
             1e6 * foam["cost_per_cell_step_s"])
            + deviations(os.path.join(w, "interfoam", "front.csv"))
            + (None,)]
    walls = {}
    for run in ("thinc_tvd", "donor_tvd", "thinc_quick"):
        vof, momentum = run.split("_")
        d = os.path.join(w, "movbed_" + run)
        s = movbed_summary(os.path.join(d, "stdout.txt"))
        wall = summary(os.path.join(d, "summary.txt"))["wall_s"]
        walls[run] = wall
        rows.append(("movbed, vof %s, momentum %s, cfl %g" % (vof, momentum, a.cfl), wall,
                     s["steps"],
                     s["us_per_cell_step"])
                    + deviations(os.path.join(d, "front.csv"))
                    + (dam_break_front.interface_width(os.path.join(d, "dam")),))
    n = a.cells
    emit("## Dam break, %d x %d cells (quasi-2-D), %.3g s simulated, serial" % (n, n, a.time))
    emit()
    emit("Tank 4a x 4a, a = 0.1461 m, column a x 2a (Martin & Moyce 1952, n^2 = 2), water/air "
         "1000/1 kg/m^3. Front = sum of the water fraction x dx over the bottom cell row, for both "
         "codes. Deviation = mean |Z - Z_MM| / Z_MM over the measured points, with the simulated "
         "T + 0.175 (gate removal, common practice) and without. Interface width: cells with "
         "0.05 < f < 0.95 per cell of interface length, at the end (movbed only).")
    emit()
    emit("| run | wall s | steps | us per cell-step | deviation (T+0.175) | deviation (no offset) "
         "| interface width, cells |")
    emit("|---|---|---|---|---|---|---|")
    for name, wall, steps, cost, d1, d0, width in rows:
        emit("| %s | %.2f | %d | %.3f | %.2f %% | %.2f %% | %s |" % (
            name, wall, steps, cost, 100 * d1, 100 * d0, "-" if width is None else "%.1f" % width))
    emit()
    emit("Wall-time ratio interFoam / movbed: " + ", ".join(
        "%s %.2f" % (r[0][len("movbed, "):], foam["wall_s"] / r[1]) for r in rows[1:]) + ".")
    for r in rows[1:]:
        emit("%s: %.2f x interFoam's steps, cost per cell-step %.2f x lower." % (
            r[0], r[2] / rows[0][2], rows[0][3] / r[3]))
    qualified = [r for r in rows[1:] if r[4] <= rows[0][4] and r[5] <= rows[0][5]]
    for r in rows[1:]:
        emit("%s: deviation %s interFoam's on both measures." % (
            r[0], "at or below" if r in qualified else "NOT at or below"))
    if a.box:
        emit()
        emit("## 3-D box, 40 fixed steps of 1e-4 s (in.box3d), serial")
        emit()
        emit("| cells | us per cell-step | pressure solve | pressure setup | momentum | vof |")
        emit("|---|---|---|---|---|---|")
        for nb in a.box:
            s = movbed_summary(os.path.join(w, "box_%d" % nb, "stdout.txt"))
            sh = s["shares"]
            emit("| %d^3 | %.3f | %.1f %% | %.1f %% | %.1f %% | %.1f %% |"
                 % (nb, s["us_per_cell_step"], sh.get("pressure solve", 0),
                    sh.get("pressure setup", 0),
                    sh.get("momentum", 0), sh.get("vof", 0)))
    emit()
    if qualified:
        best = min(qualified, key=lambda r: r[1])
        emit("speedup at equal or better front error: %s" % best[0])
        emit("speedup_vs_interfoam: %.2f" % (foam["wall_s"] / best[1]))
    else:
        emit("no movbed run reaches interFoam's front error; ratio of the THINC run:")
        emit("speedup_vs_interfoam: %.2f (not at equal error)"
             % (foam["wall_s"] / walls["thinc_tvd"]))
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("# Fluid benchmark: movbed against OpenFOAM interFoam\n\n")
            f.write("Written by `bench/fluid_vs_openfoam/run.sh` (N=%d T=%g CFL=%g); rerun it to "
                    "update. Machine: the 2-core CI machine; both codes serial, in one command.\n\n"
                    % (n, a.time, a.cfl))
            f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
