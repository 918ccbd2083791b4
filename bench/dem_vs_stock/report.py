#!/usr/bin/env python3
"""Table of bench/dem_vs_stock: speed and bulk results of every run side by side.

Reads log.NAME (LIGGGHTS 'Loop time' line), spheres_NAME.txt (final spheres) and ke_NAME.txt
(kinetic-energy history) in --workdir for the runs of run.sh, prints a Markdown table and
writes it, with the set-up and the profile (profile.txt, if present), to --out. The last line
printed is `speedup_vs_stock_serial: X`, X = loop time of stock at 1 rank / loop time of
multisphere/pgs at 1 rank (history liggghts, the mode that reproduces stock).
"""
import argparse
import datetime
import importlib.util
import os
import platform
import re

import numpy as np

RUNS = [("stock", "stock fix multisphere + pair gran", "1 x 1"),
        ("stock_np2", "stock fix multisphere + pair gran", "2 x 1"),
        ("pgs", "multisphere/pgs, history liggghts", "1 x 1"),
        ("pgs_np2", "multisphere/pgs, history liggghts", "2 x 1"),
        ("pgs_threads2", "multisphere/pgs, history liggghts", "1 x 2"),
        ("pgs_reset", "multisphere/pgs, history reset", "1 x 1"),
        ("pgs_stockint", "multisphere/pgs, history liggghts, integrator stock", "1 x 1"),
        ("pgs_stockint_threads2", "multisphere/pgs, history liggghts, integrator stock",
         "1 x 2")]


def loop_time(path):
    text = open(path).read()
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                   text)
    if not m:
        raise SystemExit("report.py: no 'Loop time' line in %s" % path)
    t, procs, steps, atoms = m[-1]
    return float(t), int(procs), int(steps), int(atoms)


def stock_contact_share(path):
    """Fraction of the stock loop time spent in pair gran and neighbour lists (LIGGGHTS' own
    timing breakdown): the part multisphere/pgs replaces."""
    text = open(path).read()
    share = 0.0
    for label in ("Pair", "Neigh"):
        m = re.findall(r"^%s +time \(%%\) = [0-9.eE+-]+ \(([0-9.eE+-]+)\)" % label, text, re.M)
        if not m:
            return None
        share += float(m[-1]) / 100.0
    return share


def bulk(tools, workdir, name):
    bounds, names, s = tools.read_dump(os.path.join(workdir, "spheres_%s.txt" % name))
    col = {n: i for i, n in enumerate(names)}
    x, y, z, r = (s[:, col[k]] for k in ("x", "y", "z", "radius"))
    zc, phi = tools.solid_fraction_profile(x, y, z, r, bounds, 0.0025, 0.002)
    height, fraction = tools.bed_height(zc, phi)
    ke = np.loadtxt(os.path.join(workdir, "ke_%s.txt" % name), comments="#").reshape(-1, 2)
    clumps = len(set(s[:, col["mol"]].astype(int)))
    return {"height": height, "fraction": fraction, "ke": float(ke[:, 1].mean()),
            "clumps": clumps, "spheres": len(x)}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workdir", default=".")
    p.add_argument("--nsteps", type=int, required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--tools", required=True, help="folder of plot_bed.py")
    args = p.parse_args()
    spec = importlib.util.spec_from_file_location("plot_bed", os.path.join(args.tools,
                                                                            "plot_bed.py"))
    tools = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tools)

    rows, ref = [], None
    for name, what, layout in RUNS:
        log = os.path.join(args.workdir, "log.%s" % name)
        if not os.path.exists(log):
            continue
        t, procs, steps, atoms = loop_time(log)
        b = bulk(tools, args.workdir, name)
        rows.append((name, what, layout, t, steps, atoms, b))
        if name == "stock":
            ref = (t, b)
    if ref is None:
        raise SystemExit("report.py: the stock serial run is missing")

    lines = ["| run | contacts | ranks x threads | loop time (s) | steps/s | sphere-steps/s "
             "| speed vs stock 1 rank | bed height (m) | solid fraction | mean KE (J) "
             "| bulk difference vs stock |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, what, layout, t, steps, atoms, b in rows:
        diff = max(abs(b[k] - ref[1][k]) / abs(ref[1][k]) for k in ("height", "fraction", "ke"))
        lines.append("| %s | %s | %s | %.2f | %.1f | %.3g | %.2f | %.4f | %.4f | %.4g | %.2f %% |"
                     % (name, what, layout, t, steps / t, steps * atoms / t, ref[0] / t,
                        b["height"], b["fraction"], b["ke"], 100 * diff))
    speedup = ref[0] / next(r[3] for r in rows if r[0] == "pgs")
    best = max((ref[0] / r[3], r[0]) for r in rows if r[0].startswith("pgs"))
    b0 = rows[0][6]
    setup = ("%d clumps, %d spheres (settled bed from bed.restart), %d steps of 5e-5 s; "
             "machine: %s, %d cores; %s" % (b0["clumps"], b0["spheres"], args.nsteps,
                                           platform.processor() or platform.machine(),
                                           os.cpu_count(), datetime.date.today().isoformat()))
    table = "\n".join(lines)
    share = stock_contact_share(os.path.join(args.workdir, "log.stock"))
    bound = ""
    if share is not None and share < 1.0:
        bound = ("Stock spends %.1f %% of its serial loop in pair gran and neighbour lists (the "
                 "part multisphere/pgs replaces; its `integrator movbed`, the default, also "
                 "replaces the clump integration, which LIGGGHTS times under Modify with walls "
                 "and gravity); replacing contacts alone can give at most %.2fx serially "
                 "(Amdahl). The pgs_stockint rows run stock's integrator with movbed's "
                 "contacts: their ratio to pgs and pgs_threads2 is what the integrator gains."
                 % (100 * share, 1.0 / (1.0 - share)))
    print(setup)
    print(table)
    if bound:
        print(bound)

    profile = os.path.join(args.workdir, "profile.txt")
    with open(args.out, "w") as f:
        f.write("# DEM benchmark: fix multisphere/pgs against stock fix multisphere\n\n")
        f.write("Generated by `bench/dem_vs_stock/run.sh` (do not edit by hand).\n\n")
        f.write(setup + "\n\n" + table + "\n\n")
        f.write("Speed ratios are loop times measured in the same command on the same machine; "
                "the bulk difference is the largest relative difference of bed height, solid "
                "fraction and mean kinetic energy from the stock serial run. The bed is settled, "
                "so N steps move it little: these columns show that every run keeps the same "
                "bed, not the settling itself (that is test styles.multisphere_pgs.bed_settled)."
                "\n\n")
        if bound:
            f.write(bound + "\n\n")
        f.write("speedup_vs_stock_serial: %.2f (multisphere/pgs serial); best %.2f (%s)\n"
                % (speedup, best[0], best[1]))
        if os.path.exists(profile):
            f.write("\n## Profile of the serial multisphere/pgs run (perf, self time)\n\n```\n")
            f.write(open(profile).read())
            f.write("```\n")
    print("best multisphere/pgs configuration: %.2f (%s)" % best)
    print("speedup_vs_stock_serial: %.2f" % speedup)


if __name__ == "__main__":
    main()
