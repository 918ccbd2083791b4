#!/usr/bin/python3
"""Tables of bench/coupled/run.sh: ten Cate speed against error, the coupling interval, and the
cost of the coupling against fluid-only. Reads the run's results.txt, prints the tables and
writes them to --out (docs/benchmarks/coupled.md)."""
import argparse
import re
import statistics

SEED_SPHERES = 301231  # the seed's headline run (docs/benchmarks/coupled.md, last section)


def settling_rows(lines):
    rows = []
    for line in lines:
        if not line.startswith("settling "):
            continue
        tag = line.split()[1]
        get = lambda rx: re.search(rx, line).group(1)  # noqa: E731
        rows.append({
            "tag": tag, "case": get(r"case=(\S+)"), "n": float(get(r" n=(\S+)")),
            "every": int(get(r"every=(\d+)")), "cells": get(r'cells="([^"]+) cells"'),
            "ranks": int(get(r"ranks=(\d+)")), "wall": float(get(r"wall ([0-9.]+) s")),
            "peak": float(get(r"peak u_z ([0-9.]+) m/s")),
            "measured": float(get(r"measured u_max ([0-9.]+) m/s")),
            "error": float(get(r"error ([-+0-9.]+) %"))})
    return rows


def cost_rows(lines):
    rows = []
    for line in lines:
        if not line.startswith("cost "):
            continue
        r = {"couple": re.search(r"couple=(\w+)", line).group(1),
             "loop": float(re.search(r"Loop time of ([0-9.]+)", line).group(1))}
        m = re.search(r"(\d+) fluid steps, ([0-9.e+-]+) s in the fluid, ([0-9.e+-]+) us per cell-step",
                      line)
        r["steps"], r["fluid"], r["per_cell_step"] = int(m.group(1)), float(m.group(2)), float(m.group(3))
        r["p_iter"] = float(re.search(r"p-iter ([0-9.]+)", line).group(1))
        f = re.search(r"forcing ([0-9.]+)%", line)
        r["forcing_share"] = float(f.group(1)) / 100 if f else 0.0
        c = re.search(r"coupling, (\d+) intervals: solid fraction ([0-9.e+-]+) ms, covered faces "
                      r"([0-9.e+-]+) ms, sphere forces ([0-9.e+-]+) ms per interval \(([0-9.e+-]+) "
                      r"us per cell, (\d+) spheres", line)
        if c:
            r["intervals"] = int(c.group(1))
            r["map"], r["faces"], r["forces"] = (float(c.group(k)) / 1e3 for k in (2, 3, 4))
            r["map_per_cell"], r["spheres"] = float(c.group(5)), int(c.group(6))
        rows.append(r)
    return rows


def spread(values, fmt):
    values = list(values)
    if len(values) == 1:
        return fmt % values[0]
    return (fmt + " (" + fmt + "–" + fmt + ")") % (statistics.mean(values), min(values), max(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("--out")
    ap.add_argument("--note", default="", help="a sentence on the conditions of this run")
    args = ap.parse_args()
    lines = open(args.results).read().splitlines()
    settle = settling_rows(lines)
    cost = cost_rows(lines)
    out = ["# Coupled benchmark", "",
           "Written by `bench/coupled/run.sh` (%s); every number below comes from that run. "
           "Machine: the project's 2-core Debian 12 machine, shared (timings vary by tens of "
           "per cent between runs)." % ("quick mode" if len(settle) < 6 else "full")
           + (" " + args.note if args.note else ""), ""]
    out += ["## ten Cate et al. (2002) settling sphere: speed against error", "",
            "Peak settling velocity against the measured u_max (tests/reference/"
            "tencate2002_settling.csv), with the wall time of the run (cases/settling_sphere/"
            "run.sh CASE D_OVER_DX; the coupling interval is its default: about half the fluid "
            "step, and at most the lubrication time).", "",
            "| case | D/Δx | cells | every | ranks | wall time (s) | peak u_z (m/s) | measured (m/s) | error |",
            "|---|---|---|---|---|---|---|---|---|"]
    for r in settle:
        if "every" in r["tag"]:
            continue
        out.append("| %s | %g | %s | %d | %d | %.0f | %.5f | %.4f | %+.2f %% |" % (
            r["case"], r["n"], r["cells"], r["every"], r["ranks"], r["wall"], r["peak"],
            r["measured"], r["error"]))
    out += ["", "## The coupling interval", "",
            "E4 at D/Δx = 6 with the interval set by hand (DEM steps of 0.2 ms; the fluid takes one "
            "step per interval here, so a shorter interval is also a shorter fluid step). The "
            "forcing acts once per fluid step; each forcing pulls the partially covered faces "
            "towards the rigid velocity, so more steps per unit time make the effective body "
            "larger and the peak lower (docs/theory/coupling.md, \"Accuracy\").", "",
            "| every | interval (ms) | wall time (s) | peak u_z (m/s) | error |", "|---|---|---|---|---|"]
    for r in settle:
        if "every" in r["tag"]:
            out.append("| %d | %.1f | %.0f | %.5f | %+.2f %% |" % (
                r["every"], 0.2 * r["every"], r["wall"], r["peak"], r["error"]))
    coupled = [r for r in cost if r["couple"] == "yes"]
    alone = [r for r in cost if r["couple"] == "no"]
    if coupled and alone:
        n = coupled[0]["steps"]
        part = lambda r, k: 1e3 * r[k] / n  # noqa: E731  ms per interval
        dem = [1e3 * (r["loop"] - r["fluid"] - (r["map"] + r["faces"] + r["forces"]) * r["intervals"]) / n
               for r in coupled]
        forcing = [1e3 * r["fluid"] * r["forcing_share"] / n for r in coupled]
        fluid_c = [1e3 * r["fluid"] * (1 - r["forcing_share"]) / n for r in coupled]
        ratio_total = [c["loop"] / a["loop"] for c, a in zip(coupled, alone)]
        ratio_fluid = [(c["fluid"] + (c["map"] + c["faces"] + c["forces"]) * c["intervals"]) /
                       a["fluid"] for c, a in zip(coupled, alone)]
        # the coupling's own work against the fluid step it serves
        ratio_own = [(c["fluid"] + (c["map"] + c["faces"] + c["forces"]) * c["intervals"]) /
                     (c["fluid"] * (1 - c["forcing_share"])) for c in coupled]
        out += ["", "## What coupling costs", "",
                "A gravel bed (bench/coupled/in.bed_flow: %d spheres seen on the rank, 60 × 30 × "
                "40 cells of 10 mm, periodic channel driven by a slope of 0.01, 100 DEM steps of "
                "50 µs per coupling interval, one fluid step per interval), coupled and fluid-only "
                "(the same fluid without particles: same grid, same %d steps), 1 rank, %d rounds "
                "alternating (mean, and range):" % (coupled[0]["spheres"], n, len(coupled)), "",
                "| part | ms per interval |", "|---|---|",
                "| fluid (coupled run, forcing excluded) | %s |" % spread(fluid_c, "%.1f"),
                "| forcing (stage 4b) | %s |" % spread(forcing, "%.2f"),
                "| solid fraction | %s |" % spread((1e3 * r["map"] for r in coupled), "%.1f"),
                "| covered faces | %s |" % spread((1e3 * r["faces"] for r in coupled), "%.2f"),
                "| sphere forces (incl. reverse communication) | %s |" % spread(
                    (1e3 * r["forces"] for r in coupled), "%.2f"),
                "| DEM (100 steps of fix multisphere/pgs, walls, gravity, the fluid force) | %s |"
                % spread(dem, "%.1f"),
                "| fluid-only run: fluid | %s |" % spread((part(r, "fluid") for r in alone), "%.1f"),
                "", "Pressure iterations per fluid step (three RK stages): coupled %s, fluid-only "
                "%s. NOTE: without the bed the slope drives a plug flow whose pressure is "
                "hydrostatic, which the solver finds almost at once; most of the coupled fluid's "
                "extra cost is the pressure solve of a real flow around the grains, not the "
                "coupling itself." % (spread((r["p_iter"] for r in coupled), "%.0f"),
                                      spread((r["p_iter"] for r in alone), "%.0f")),
                "", "- coupled / fluid-only, whole loop (DEM included): **%s**" % spread(ratio_total, "%.2f"),
                "- coupled / fluid-only, fluid and coupling only (without the DEM's own cost): "
                "**%s** (goal ≤ 1.5, moonshot 1.2)" % spread(ratio_fluid, "%.2f"),
                "- (fluid + coupling) / fluid of the same coupled run, i.e. what the coupling's own "
                "work (solid fraction, faces, forcing, forces) adds to the fluid step it serves: "
                "**%s**" % spread(ratio_own, "%.2f")]
        per_sphere = [1e6 * r["map"] / r["spheres"] for r in coupled]
        out += ["- solid fraction: %s µs per sphere, %s µs per cell of the block" % (
            spread(per_sphere, "%.2f"), spread((r["map_per_cell"] for r in coupled), "%.3f")),
            "", "The seed's headline run maps %d spheres every interval. The mapping cost grows "
            "with the spheres (the cells they cut and their columns), not with the cells of the "
            "box: at %.1f µs per sphere that is %.1f s per interval on one core, %.2f s on 64 "
            "(a ten-cell-per-diameter sphere cuts more cells but uses fewer columns per cell, so "
            "the cost per sphere changes little with resolution)." % (
                SEED_SPHERES, statistics.mean(per_sphere),
                statistics.mean(per_sphere) * SEED_SPHERES / 1e6,
                statistics.mean(per_sphere) * SEED_SPHERES / 64e6)]
    text = "\n".join(out) + "\n"
    print(text)
    if args.out:
        open(args.out, "w").write(text)


if __name__ == "__main__":
    main()
