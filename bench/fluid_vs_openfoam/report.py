#!/usr/bin/python3
"""Tables of bench/fluid_vs_openfoam/run.sh: movbed's fluid against interFoam, speed and error.

Usage: report.py WORK --cells N --time T --cfl C --repeats R --res 48 96 144 192 --box 32 64 128
                 [--markdown FILE] [--plot PNG]
Speed: wall time of each whole run (process start to end, output included), fluid steps and
time per cell-step (interFoam: ExecutionTime / (cells x steps), as DESIGN.md defines it; movbed:
its own fluid time per cell-step from the run summary). Each dam-break run was repeated R times,
alternating interFoam and movbed; the tables give the median and the range. Error: mean relative
front deviation against Martin & Moyce (1952) with the simulated T shifted by 0.175 (gate
removal) and without. The last line is `speedup_vs_interfoam: X`, X = the median over the
repeats of interFoam wall / the wall of the fastest movbed run whose front deviation is at or
below interFoam's on both measures (the issue's "at equal or better error"); if none is, the
THINC run's ratio, marked as not at equal error.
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
    it = re.search(r"pressure solves per step, (\S+) PCG iterations per solve", text)
    return {"steps": int(m.group(1)), "fluid_s": float(m.group(2)),
            "us_per_cell_step": float(m.group(3)), "shares": shares,
            "iterations": float(it.group(1)) if it else float("nan")}


def deviations(front_csv):
    data = np.genfromtxt(front_csv, delimiter=",", names=True)
    d1, _ = dam_break_front.deviation(data["T"], data["Z"], 0.175)
    d0, _ = dam_break_front.deviation(data["T"], data["Z"], 0.0)
    return d1, d0


RUNS = [("thinc_tvd_1", "thinc", "tvd", 1), ("donor_tvd_1", "donor", "tvd", 1),
        ("thinc_quick_1", "thinc", "quick", 1), ("thinc_tvd_3", "thinc", "tvd", 3)]


def median_range(values):
    v = sorted(values)
    return float(np.median(v)), v[0], v[-1]


def foam_run(d):
    s = summary(os.path.join(d, "summary.txt"))
    return {"wall": s["wall_s"], "steps": int(s["steps"]),
            "cost": 1e6 * s["cost_per_cell_step_s"]} | dict(
        zip(("d1", "d0"), deviations(os.path.join(d, "front.csv"))))


def movbed_run(d):
    s = movbed_summary(os.path.join(d, "stdout.txt"))
    return {"wall": summary(os.path.join(d, "summary.txt"))["wall_s"], "steps": s["steps"],
            "cost": s["us_per_cell_step"], "shares": s["shares"],
            "iterations": s["iterations"]} | dict(
        zip(("d1", "d0"), deviations(os.path.join(d, "front.csv")))) | {
        "width": dam_break_front.interface_width(os.path.join(d, "dam"))}


def pressure_line(path):
    """The solver's description from the fluid's set-up line ("...; pressure: X")."""
    with open(path) as f:
        for line in f:
            if "; pressure: " in line:
                return line.split("; pressure: ", 1)[1].strip()
    return "not found in " + path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work")
    ap.add_argument("--cells", type=int, required=True)
    ap.add_argument("--time", type=float, required=True)
    ap.add_argument("--cfl", type=float, required=True)
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--res", type=int, nargs="*", default=[])
    ap.add_argument("--box", type=int, nargs="*", default=[])
    ap.add_argument("--markdown")
    ap.add_argument("--plot")
    a = ap.parse_args()
    w = a.work
    lines = []
    emit = lambda s="": (print(s), lines.append(s))  # noqa: E731
    fmt = lambda m, lo, hi, f="%.2f": (f + " (" + f + "–" + f + ")") % (m, lo, hi)  # noqa: E731

    repeats = range(1, a.repeats + 1)
    foam = [foam_run(os.path.join(w, "r%d" % r, "interfoam")) for r in repeats]
    runs = {key: [movbed_run(os.path.join(w, "r%d" % r, "movbed_" + key)) for r in repeats]
            for key, *_ in RUNS}
    n = a.cells
    emit("## Dam break, %d x %d cells (quasi-2-D), %.3g s simulated, serial, %d repeats"
         % (n, n, a.time, a.repeats))
    emit()
    emit("Tank 4a x 4a, a = 0.1461 m, column a x 2a (Martin & Moyce 1952, n^2 = 2), water/air "
         "1000/1 kg/m^3. Front = sum of the water fraction x dx over the bottom cell row, for both "
         "codes. Deviation = mean |Z - Z_MM| / Z_MM over the measured points, with the simulated "
         "T + 0.175 (gate removal, common practice) and without. Interface width: cells with "
         "0.05 < f < 0.95 per cell of interface length, at the end (movbed only). Wall time and "
         "the ratio: median (range) of the repeats, each repeat running interFoam and then the "
         "movbed runs. `projections`: pressure solves per step (1, the default; 3, the scheme "
         "before 2026-12-22).")
    emit()
    emit("| run | wall s | interFoam wall / this | steps | us per cell-step | PCG iterations per "
         "solve | deviation (T+0.175) | deviation (no offset) | interface width, cells |")
    emit("|---|---|---|---|---|---|---|---|---|")
    emit("| interFoam (OpenFOAM 1912, MULES) | %s | 1 | %d | %.3f | - | %.2f %% | %.2f %% | - |"
         % (fmt(*median_range([f["wall"] for f in foam])), foam[0]["steps"],
            np.median([f["cost"] for f in foam]), 100 * foam[0]["d1"], 100 * foam[0]["d0"]))
    ratios, labels = {}, {}
    for key, vof, momentum, projections in RUNS:
        rs = runs[key]
        ratios[key] = [f["wall"] / r["wall"] for f, r in zip(foam, rs)]
        labels[key] = "movbed, vof %s, momentum %s, projections %d, cfl %g" % (
            vof, momentum, projections, a.cfl)
        r0 = rs[0]
        emit("| %s | %s | %s | %d | %.3f | %.1f | %.2f %% | %.2f %% | %.1f |"
             % (labels[key], fmt(*median_range([r["wall"] for r in rs])),
                fmt(*median_range(ratios[key])), r0["steps"],
                np.median([r["cost"] for r in rs]), r0["iterations"], 100 * r0["d1"],
                100 * r0["d0"], r0["width"]))
    emit()
    qualified = [key for key, *_ in RUNS
                 if runs[key][0]["d1"] <= foam[0]["d1"] and runs[key][0]["d0"] <= foam[0]["d0"]]
    for key, *_ in RUNS:
        emit("%s: deviation %s interFoam's on both measures." % (
            labels[key], "at or below" if key in qualified else "NOT at or below"))

    if a.res:
        emit()
        emit("## Speed against error: both codes at %s cells" % ", ".join("%d^2" % r for r in a.res))
        emit()
        emit("One run each (movbed: vof thinc, momentum tvd, projections 1, cfl %g). The plot "
             "speed_vs_error.png shows both errors below against wall time." % a.cfl)
        emit()
        emit("| cells | interFoam wall s | interFoam deviation (T+0.175 / no offset) | interFoam "
             "difference from its %d^2 | movbed wall s | movbed deviation (T+0.175 / no offset) "
             "| movbed difference from its %d^2 | wall ratio |" % (a.res[-1], a.res[-1]))
        emit("|---|---|---|---|---|---|---|---|")
        sweep = []
        for nr in a.res:
            f = foam_run(os.path.join(w, "res", "interfoam_%d" % nr))
            m = movbed_run(os.path.join(w, "res", "movbed_%d" % nr))
            sweep.append((nr, f, m))
        fine = {code: os.path.join(w, "res", "%s_%d" % (code, a.res[-1], ))
                for code in ("interfoam", "movbed")}
        for nr, f, m in sweep:
            f["self"] = front_difference(os.path.join(w, "res", "interfoam_%d" % nr),
                                         fine["interfoam"])
            m["self"] = front_difference(os.path.join(w, "res", "movbed_%d" % nr), fine["movbed"])
            emit("| %d^2 | %.2f | %.2f %% / %.2f %% | %s | %.2f | %.2f %% / %.2f %% | %s | %.2f |"
                 % (nr, f["wall"], 100 * f["d1"], 100 * f["d0"], percent(f["self"]), m["wall"],
                    100 * m["d1"], 100 * m["d0"], percent(m["self"]), f["wall"] / m["wall"]))
        emit()
        emit("The deviation from Martin & Moyce does not fall with the grid for either code: it is "
             "set by the experiment and the gate-removal offset, not by resolution. The "
             "difference from the same code's finest run (mean |Z - Z_fine| / Z_fine over the "
             "outputs every 0.005 s) shows each code converging.")
        if a.plot:
            plot(sweep, a.plot)
            emit()
            emit("![front deviation against wall time](speed_vs_error.png)")

    if a.box:
        emit()
        emit("## 3-D box, 40 fixed steps of 1e-4 s (in.box3d)")
        emit()
        for t in (1, 2):  # the solver as each thread count's run set it up
            emit("Pressure solver at %d thread(s): %s." % (t, pressure_line(os.path.join(
                w, "box_%d_np1_t%d_r1" % (a.box[-1], t), "stdout.txt"))))
        emit()
        emit("| cells | ranks | threads | repeat | us per cell-step | PCG iterations per solve | "
             "pressure solve | pressure setup | momentum | vof | projection | checks | halo "
             "exchange | reductions |")
        emit("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        big = a.box[-1]
        boxes = [(nb, 1, 1, 1) for nb in a.box[:-1]] + [
            (big, ranks, threads, r) for r in repeats for ranks, threads in ((1, 1), (2, 1), (1, 2))]
        cost = {}
        for nb, ranks, threads, r in boxes:
            s = movbed_summary(os.path.join(w, "box_%d_np%d_t%d_r%d" % (nb, ranks, threads, r),
                                            "stdout.txt"))
            sh = s["shares"]
            cost[(nb, ranks, threads, r)] = s["us_per_cell_step"]
            emit("| %d^3 | %d | %d | %d | %.3f | %.1f | %s |" % (
                nb, ranks, threads, r, s["us_per_cell_step"], s["iterations"], " | ".join(
                    "%.1f %%" % sh.get(k, 0) for k in (
                        "pressure solve", "pressure setup", "momentum", "vof", "projection",
                        "checks", "halo exchange", "reductions"))))
        emit()
        ranks_ratio = [cost[(big, 1, 1, r)] / cost[(big, 2, 1, r)] for r in repeats]
        threads_ratio = [cost[(big, 1, 1, r)] / cost[(big, 1, 2, r)] for r in repeats]
        emit("At %d^3 (cost per cell-step is wall time in the fluid per cell-step; each repeat "
             "runs 1 rank, 2 ranks, 2 threads in turn), median (range) over %d repeats: 2 ranks / "
             "1 rank %s x, 2 threads / 1 thread %s x." % (
                 big, a.repeats, fmt(*median_range(ranks_ratio)),
                 fmt(*median_range(threads_ratio))))
    emit()
    if qualified:
        best = min(qualified, key=lambda k: np.median([r["wall"] for r in runs[k]]))
        m, lo, hi = median_range(ratios[best])
        emit("speedup at equal or better front error: %s, range %.2f–%.2f over %d repeats"
             % (labels[best], lo, hi, a.repeats))
        emit("speedup_vs_interfoam: %.2f" % m)
    else:
        emit("no movbed run reaches interFoam's front error; ratio of the THINC run:")
        emit("speedup_vs_interfoam: %.2f (not at equal error)"
             % median_range(ratios["thinc_tvd_1"])[0])
    if a.markdown:
        with open(a.markdown, "w") as f:
            f.write("# Fluid benchmark: movbed against OpenFOAM interFoam\n\n")
            f.write("Written by `bench/fluid_vs_openfoam/run.sh` (N=%d T=%g CFL=%g REPEATS=%d); "
                    "rerun it to update. Machine: the 2-core CI machine; both codes serial "
                    "unless a row says otherwise, in one command.\n\n"
                    % (n, a.time, a.cfl, a.repeats))
            f.write("\n".join(lines) + "\n")


def front_difference(run, fine):
    """Mean relative difference of the front history of `run` from that of `fine`."""
    a = np.genfromtxt(os.path.join(run, "front.csv"), delimiter=",", names=True)
    b = np.genfromtxt(os.path.join(fine, "front.csv"), delimiter=",", names=True)
    if os.path.samefile(run, fine):
        return None
    z = np.interp(a["T"], b["T"], b["Z"])
    keep = a["T"] <= b["T"][-1]
    return float(np.mean(np.abs(a["Z"][keep] - z[keep]) / z[keep]))


def percent(x):
    return "-" if x is None else "%.2f %%" % (100 * x)


def plot(sweep, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, idx, style in (("interFoam (OpenFOAM 1912)", 1, "s-"), ("movbed", 2, "o-")):
        x = [row[idx]["wall"] for row in sweep]
        y = [100 * row[idx]["d1"] for row in sweep]
        ax.plot(x, y, style, label=name)
        for row, xi, yi in zip(sweep, x, y):
            ax.annotate("%d^2" % row[0], (xi, yi), textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        rows = [row for row in sweep if row[idx]["self"] is not None]
        bx.plot([row[idx]["wall"] for row in rows], [100 * row[idx]["self"] for row in rows],
                style, label=name)
        for row in rows:
            bx.annotate("%d^2" % row[0], (row[idx]["wall"], 100 * row[idx]["self"]),
                        textcoords="offset points", xytext=(4, 4), fontsize=8)
    for axis in (ax, bx):
        axis.set_xscale("log")
        axis.set_xlabel("wall time, s (serial, this machine)")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend()
    ax.set_ylabel("front deviation from Martin & Moyce, % (T + 0.175)")
    ax.set_title("Dam break: error against the experiment")
    bx.set_yscale("log")
    bx.set_ylabel("front difference from the code's %d^2 run, %%" % sweep[-1][0])
    bx.set_title("Dam break: grid convergence against cost")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote %s" % path)


if __name__ == "__main__":
    main()
