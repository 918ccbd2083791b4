#!/usr/bin/env python3
"""Tables of bench/dem_vs_stock: speed and bulk results of every run side by side, per scene.

Reads, in --workdir, for each scene S, run NAME and repeat R of run.sh: log.S_NAME_R (LIGGGHTS
'Loop time' line), spheres_S_NAME_R.txt (final spheres) and ke_S_NAME_R.txt (kinetic-energy
history); prints a Markdown table per scene (loop time of every repeat, ns per sphere-step,
speed against stock at 1 rank per repeat with median and spread, neighbour rebuilds, the pair
counts of multisphere/pgs, 2-rank and 2-thread scaling, bulk results, how steady the host was)
and writes them, with the set-up and the profiles (profile_S.txt, if present), to --out. The
last line printed is `speedup_vs_stock_serial: S X (lo-hi), ...`: per scene, the median over
repeats of the stock 1-rank loop time over the multisphere/pgs 1-rank loop time of the same
repeat (history liggghts, the mode that reproduces stock), with its range, and the scenes
during which the host was busy (BUSY_SPREAD); the line before it gives the same with keyword
search moved (the default with history reset).
"""
import argparse
import datetime
import importlib.util
import os
import platform
import re

import numpy as np

RUNS = [("stock", "stock fix multisphere + pair gran", "1 x 1"),
        ("pgs", "multisphere/pgs, history liggghts", "1 x 1"),
        ("stock_np2", "stock fix multisphere + pair gran", "2 x 1"),
        ("pgs_np2", "multisphere/pgs, history liggghts", "2 x 1"),
        ("pgs_threads2", "multisphere/pgs, history liggghts", "1 x 2"),
        ("pgs_reset", "multisphere/pgs, history reset", "1 x 1"),
        ("pgs_stockint", "multisphere/pgs, history liggghts, integrator stock", "1 x 1"),
        ("pgs_nosort", "multisphere/pgs, history liggghts, sort 0", "1 x 1"),
        ("pgs_threads2_nosort", "multisphere/pgs, history liggghts, sort 0", "1 x 2"),
        ("pgs_np2_allghosts", "multisphere/pgs, history liggghts, ghost_update all", "2 x 1"),
        ("pgs_np2_cma", "multisphere/pgs, history liggghts, Open MPI's copy by the kernel "
         "(btl_vader_single_copy_mechanism cma)", "2 x 1"),
        ("pgs_moved", "multisphere/pgs, history liggghts, search moved", "1 x 1"),
        ("pgs_moved_np2", "multisphere/pgs, history liggghts, search moved", "2 x 1"),
        ("pgs_moved_threads2", "multisphere/pgs, history liggghts, search moved", "1 x 2"),
        ("pgs_core0", "multisphere/pgs, history liggghts, pinned to core 0", "1 x 1"),
        ("pgs_core1", "multisphere/pgs, history liggghts, pinned to core 1", "1 x 1"),
        ("pgs_pair0", "multisphere/pgs, history liggghts, core 0, pgs_pair1 at the same time",
         "1 x 1"),
        ("pgs_pair1", "multisphere/pgs, history liggghts, core 1, pgs_pair0 at the same time",
         "1 x 1")]
# Above this spread of the same serial run within one bench run (largest over smallest, minus
# one), the host was busy: in the run of 2026-12-24 that the docs quote the same serial run
# spread by 11 % at most (the rain's, 6.78-7.49 s), in the runs the host spoiled by 47-139 %.
BUSY_SPREAD = 0.15
SCENES = {"bed": "the settled bed (bed.restart)",
          "rain": "a cloud of clumps falling at 2 m/s onto the settled bed (rain.restart)"}


def rebuilds(path):
    m = re.findall(r"^Neighbor list builds = (\d+)", open(path).read(), re.M)
    return int(m[-1]) if m else None


def pair_counts(path):
    """Mean candidate, touching and tested pairs over the thermo lines (f_ID[2], [3], [7] of
    multisphere/pgs, all ranks), the first line (every pair tested at the set-up) left out;
    None for a run without them (stock)."""
    names, rows = None, []
    for line in open(path):
        words = line.split()
        if words[:2] == ["Step", "Atoms"]:
            names = words
        elif names and len(words) == len(names) and words[0].isdigit():
            rows.append(words)
    if names is None or "clumps[7" not in names or len(rows) < 2:
        return None
    cols = [names.index(k) for k in ("clumps[2", "clumps[3", "clumps[7")]
    return np.array([[float(r[c]) for c in cols] for r in rows[1:]]).mean(axis=0)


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


THREADED = ("integrate", "place spheres", "pair rebuild", "gather", "contacts", "clump sums",
            "skin check", "walls")


def stage_seconds(path):
    """The fix's stage line at the end of a run: stage -> (largest over ranks, mean) seconds;
    None without one (stock)."""
    m = re.findall(r"seconds per stage \(largest over ranks / mean\): (.*)$",
                   open(path).read(), re.M)
    if not m:
        return None
    stages = {}
    for item in m[-1].split(","):
        name, largest, _, mean = item.strip().rsplit(" ", 3)
        stages[name] = (float(largest), float(mean))
    return stages


def liggghts_comm(path):
    """Seconds in LIGGGHTS' own ghost communication ('Comm time' of its breakdown)."""
    m = re.findall(r"^Comm +time \(%\) = ([0-9.eE+-]+)", open(path).read(), re.M)
    return float(m[-1]) if m else None


def ghosts_kept(path):
    """Ghosts per rank: all, those within reach of a contact, and those the ghost update kept
    current (the fix's line at the end of the run; None without it)."""
    m = re.findall(r"ghosts per rank \(mean over the rebuilds and ranks\): ([0-9]+), of them "
                   r"([0-9]+) within reach of a contact \(searched and gathered\) and ([0-9]+) "
                   r"kept current", open(path).read())
    return tuple(int(v) for v in m[-1]) if m else None


def stage_scaling(workdir, scene, runs):
    """Per threaded stage, and for the rest of the loop (outside the threaded stages:
    LIGGGHTS' step and the fix's own serial stages, body exchange and clump sort): the
    1-thread time over the 2-thread time of the same repeat, and the stage's share
    of the 1-thread loop; [] where a log lacks the stage line."""
    ratios = {k: [] for k in THREADED + ("rest of the loop",)}
    shares = {k: [] for k in ratios}
    for rep, (t1, t2) in enumerate(zip(runs["pgs"]["times"], runs["pgs_threads2"]["times"]), 1):
        one = stage_seconds(os.path.join(workdir, "log.%s_pgs_%d" % (scene, rep)))
        two = stage_seconds(os.path.join(workdir, "log.%s_pgs_threads2_%d" % (scene, rep)))
        if one is None or two is None or not all(k in one and k in two for k in THREADED):
            return []
        pairs = {k: (one[k][1], two[k][1]) for k in THREADED}
        pairs["rest of the loop"] = (t1 - sum(one[k][1] for k in THREADED),
                                     t2 - sum(two[k][1] for k in THREADED))
        for k, (a, b) in pairs.items():
            if a > 0 and b > 0:
                ratios[k].append(a / b)
                shares[k].append(a / t1)
    return ["%s %s (%.0f %%)" % (k, spread(ratios[k]), 100 * float(np.median(shares[k])))
            for k in ratios if len(ratios[k]) == len(runs["pgs"]["times"])]


def bounds(workdir, scene, runs):
    """What bounds the parallel runs, per repeat: the share of the serial loop outside the
    fix's threaded stages (LIGGGHTS' step, gravity, output: one thread) and the 2-thread
    speed-up it allows (Amdahl), and at 2 ranks the body exchange (with the waits for the
    slower rank) and LIGGGHTS' ghost communication."""
    lines = []
    serial, bound = [], []
    for rep, t in enumerate(runs["pgs"]["times"], 1):
        st = stage_seconds(os.path.join(workdir, "log.%s_pgs_%d" % (scene, rep)))
        if st is None or not all(k in st for k in THREADED):
            return lines
        rest = max(0.0, 1.0 - sum(st[k][1] for k in THREADED) / t)
        serial.append(100 * rest)
        bound.append(1.0 / (rest + (1.0 - rest) / 2.0))
    lines.append("multisphere/pgs at 1 rank, 1 thread: %s %% of the loop is outside the fix's "
                 "threaded stages (LIGGGHTS' step, gravity, output: one thread), so 2 threads can "
                 "gain at most %s (Amdahl)" % (spread(serial), spread(bound)))
    if "pgs_threads2" in runs:
        stages = stage_scaling(workdir, scene, runs)
        if stages:
            lines.append("multisphere/pgs, 2 threads / 1 thread stage by stage (the fix's stage "
                         "times of the same repeat; median over repeats, range in brackets, and "
                         "the stage's share of the serial loop): " + ", ".join(stages))
    if "pgs_np2" in runs:
        exch, comm, loop, kept = [], [], [], None
        for rep, t in enumerate(runs["pgs_np2"]["times"], 1):
            log = os.path.join(workdir, "log.%s_pgs_np2_%d" % (scene, rep))
            st, c = stage_seconds(log), liggghts_comm(log)
            if st is None or c is None or "body exchange" not in st:
                return lines
            exch.append(st["body exchange"][1])
            comm.append(c)
            loop.append(t)
            kept = ghosts_kept(log) or kept
        lines.append("multisphere/pgs at 2 ranks: of a %s s loop, the fix's body exchange takes "
                     "%s s (mean over the ranks, with the waits for the slower rank) and "
                     "LIGGGHTS' ghost communication %s s (medians, range in brackets)"
                     % (spread(loop), spread(exch), spread(comm)))
        if kept:
            lines.append("multisphere/pgs at 2 ranks: %d ghosts per rank, of them %d within "
                         "reach of a contact (searched and gathered at every step) and %d (%.0f "
                         "%%: those of contact candidates and the ghost images of the rank's "
                         "clumps) kept current by the ghost update of every step (keyword "
                         "ghost_update)" % (kept[0], kept[1], kept[2],
                                            100.0 * kept[2] / max(kept[0], 1)))
        # if all else halved exactly and the fix's exchanges cost nothing: T1 / (T1 / 2 + comm)
        alone = [t1 / (0.5 * t1 + c) for t1, c in zip(runs["pgs"]["times"], comm)]
        lines.append("LIGGGHTS' ghost communication alone (forward x, v, omega to the ghosts "
                     "read, and at rebuilds the migration and the new ghosts: its Comm time) bounds "
                     "2 ranks at %s over 1 rank: "
                     "the serial loop halved exactly plus that communication" % spread(alone))
    return lines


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


def spread(values):
    return "%.2f (%.2f-%.2f)" % (float(np.median(values)), min(values), max(values))


def round_trip(path):
    """The round trip in ns of a cross_core output file, or None."""
    if not os.path.exists(path):
        return None
    m = re.search(r"round trip ([0-9]+) ns", open(path).read())
    return int(m.group(1)) if m else None


def memory_gain(path):
    """Both cores' sequential read from memory at once over one core's (cross_core), or None."""
    if not os.path.exists(path):
        return None
    m = re.search(r"([0-9.]+) GB/s on one core, ([0-9.]+) GB/s on both", open(path).read())
    return float(m.group(2)) / float(m.group(1)) if m else None


def scene_table(tools, workdir, scene, repeats):
    """Rows of one scene: per run its loop times, atoms, steps and bulk results of repeat 1."""
    runs = {}
    for name, what, layout in RUNS:
        times = []
        for rep in range(1, repeats + 1):
            log = os.path.join(workdir, "log.%s_%s_%d" % (scene, name, rep))
            if not os.path.exists(log):
                break
            t, procs, steps, atoms = loop_time(log)
            times.append(t)
        if len(times) != repeats:
            continue
        runs[name] = {"what": what, "layout": layout, "times": times, "steps": steps,
                      "atoms": atoms, "bulk": bulk(tools, workdir, "%s_%s_1" % (scene, name)),
                      "rebuilds": rebuilds(os.path.join(workdir, "log.%s_%s_1" % (scene, name))),
                      "pairs": pair_counts(os.path.join(workdir, "log.%s_%s_1" % (scene, name)))}
    if "stock" not in runs or "pgs" not in runs:
        raise SystemExit("report.py: scene %s lacks the stock or pgs serial runs" % scene)
    stock = runs["stock"]
    lines = ["| run | contacts | ranks x threads | loop time (s), each repeat "
             "| ns per sphere-step | speed vs stock 1 rank, median (range) | neighbour rebuilds "
             "| pairs: candidates / touching / tested per step "
             "| bed height (m) | solid fraction | mean KE (J) | bulk difference vs stock |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in runs.items():
        b, ref = r["bulk"], stock["bulk"]
        diff = max(abs(b[k] - ref[k]) / abs(ref[k]) for k in ("height", "fraction", "ke"))
        ns = 1e9 * float(np.median(r["times"])) / (r["steps"] * r["atoms"])
        speed = [a / t for a, t in zip(stock["times"], r["times"])]
        pairs = "-" if r["pairs"] is None else "%.0f / %.0f / %.0f" % tuple(r["pairs"])
        lines.append("| %s | %s | %s | %s | %.0f | %s | %s | %s | %.4f | %.4f | %.4g | %.2f %% |"
                     % (name, r["what"], r["layout"], " / ".join("%.2f" % t for t in r["times"]),
                        ns, spread(speed), r["rebuilds"], pairs, b["height"], b["fraction"],
                        b["ke"], 100 * diff))
    pgs = runs["pgs"]["times"]
    scaling = []
    # The host's steadiness over the scene: the same serial multisphere/pgs run three times in
    # every repeat (pgs, pgs_core0, pgs_core1) and stock's serial run once.
    same = [t for k in ("pgs", "pgs_core0", "pgs_core1") if k in runs for t in runs[k]["times"]]
    vary = [max(v) / min(v) - 1.0 for v in (same, stock["times"])]
    busy = max(vary) > BUSY_SPREAD
    scaling.append("the host over this scene: the serial multisphere/pgs run (pgs, and pgs_core0 "
                   "and pgs_core1 where timed, are the same run) took %.2f-%.2f s (+%.0f %%), "
                   "stock's serial run %.2f-%.2f s (+%.0f %%)%s"
                   % (min(same), max(same), 100 * vary[0], min(stock["times"]),
                      max(stock["times"]), 100 * vary[1],
                      "; more than %.0f %%: the host was busy and this scene's ratios are not "
                      "reliable (a busy host slows the serial runs more than the parallel ones: "
                      "docs/theory/clump_contacts.md, \"Performance and its limit\")"
                      % (100 * BUSY_SPREAD) if busy else ""))
    trips = [round_trip(os.path.join(workdir, "cross_core_%s_%d.txt" % (scene, rep)))
             for rep in range(1, repeats + 1)]
    memory = [memory_gain(os.path.join(workdir, "cross_core_%s_%d.txt" % (scene, rep)))
              for rep in range(1, repeats + 1)]
    if "pgs_threads2" in runs and None not in trips:
        both = (", and what both cores read from memory at once over one core"
                if None not in memory else "")
        scaling.append("multisphere/pgs, 2 threads / 1 thread in each repeat, with the cores' "
                       "round trip measured just before it%s: " % both + ", ".join(
                           "%.2f (%d ns%s)" % (a / t, trip, "" if m is None else ", %.2f" % m)
                           for a, t, trip, m in
                           zip(pgs, runs["pgs_threads2"]["times"], trips, memory)))
    for name, label in (("stock_np2", "stock, 2 ranks / 1 rank"),
                        ("pgs_np2", "multisphere/pgs, 2 ranks / 1 rank"),
                        ("pgs_threads2", "multisphere/pgs, 2 threads / 1 thread"),
                        ("pgs_stockint", "multisphere/pgs, integrator movbed / stock")):
        if name not in runs:
            continue
        base = stock["times"] if name == "stock_np2" else pgs
        scaling.append("%s: %s" % (label, spread([a / t if name != "pgs_stockint" else t / a
                                                   for a, t in zip(base, runs[name]["times"])])))
    # keyword sort (on by default): what it gains over sort 0, at 1 and at 2 threads
    for name, ref, label in (("pgs", "pgs_nosort", "1 thread"),
                             ("pgs_threads2", "pgs_threads2_nosort", "2 threads")):
        if name in runs and ref in runs:
            scaling.append("multisphere/pgs, keyword sort (the default, every 1000 steps) over "
                           "sort 0, %s: %s" % (label, spread([a / t for a, t in zip(
                               runs[ref]["times"], runs[name]["times"])])))
    # keyword ghost_update needed (the default) over all: what the restricted ghost update gains
    if "pgs_np2" in runs and "pgs_np2_allghosts" in runs:
        scaling.append("multisphere/pgs, keyword ghost_update needed (the default) over all, 2 "
                       "ranks: %s" % spread([a / t for a, t in zip(
                           runs["pgs_np2_allghosts"]["times"], runs["pgs_np2"]["times"])]))
        scaling.append("multisphere/pgs with ghost_update all, 2 ranks / 1 rank: %s" % spread(
            [a / t for a, t in zip(pgs, runs["pgs_np2_allghosts"]["times"])]))
    # the messages between the ranks copied by the kernel (CMA, Open MPI's default) rather than
    # through shared memory (the launcher's choice where the kernel isolates page tables; the
    # log of pgs_np2 says which it used)
    if "pgs_np2" in runs and "pgs_np2_cma" in runs:
        chosen = "movbed: Open MPI copies the messages between ranks on a node through shared"
        log = open(os.path.join(workdir, "log.%s_pgs_np2_1" % scene)).read()
        used = ("through shared memory here" if chosen in log
                else "here Open MPI's default, the same")
        scaling.append("multisphere/pgs, 2 ranks, the launcher's copy of the messages between "
                       "the ranks (%s) over Open MPI's copy by the kernel (CMA, mpirun --mca "
                       "btl_vader_single_copy_mechanism cma): %s; 2 ranks / 1 rank with CMA: %s"
                       % (used, spread([a / t for a, t in zip(runs["pgs_np2_cma"]["times"],
                                                              runs["pgs_np2"]["times"])]),
                          spread([a / t for a, t in zip(pgs, runs["pgs_np2_cma"]["times"])])))
    # keyword search moved (the default with history reset) over the full search, and its scaling
    for name, ref, label in (("pgs_moved", "pgs", "1 rank"), ("pgs_moved_np2", "pgs_np2", "2 ranks"),
                             ("pgs_moved_threads2", "pgs_threads2", "2 threads")):
        if name in runs and ref in runs:
            scaling.append("multisphere/pgs, keyword search moved over search full, %s: %s"
                           % (label, spread([a / t for a, t in zip(runs[ref]["times"],
                                                                   runs[name]["times"])])))
    for name, label in (("pgs_moved_np2", "2 ranks / 1 rank"),
                        ("pgs_moved_threads2", "2 threads / 1 thread")):
        if name in runs and "pgs_moved" in runs:
            scaling.append("multisphere/pgs with search moved, %s: %s" % (label, spread(
                [a / t for a, t in zip(runs["pgs_moved"]["times"], runs[name]["times"])])))
    if "pgs_core0" in runs and "pgs_core1" in runs:
        # An even split over both cores finishes when the slower half does: at most
        # 2 x fast / slow over the fast core's serial time, per repeat.
        c0, c1 = runs["pgs_core0"]["times"], runs["pgs_core1"]["times"]
        ceiling = [2.0 * min(a, b) / max(a, b) for a, b in zip(c0, c1)]
        scaling.append("the cores at the time: serial multisphere/pgs pinned to core 0 / core 1 "
                       "%s s; two equal halves on them gain at most %s over the faster core "
                       "(2 x fast / slow)" % (" / ".join("%.2f" % float(np.median(c))
                                                         for c in (c0, c1)), spread(ceiling)))
    if all(k in runs for k in ("pgs_core0", "pgs_core1", "pgs_pair0", "pgs_pair1")):
        # Two copies of the serial run at once share the host's caches and memory: what the
        # second core gives when both work, as a guide to what 2 threads (one copy of the data
        # between them, so less than two copies' traffic) can gain.
        alone = [min(a, b) for a, b in zip(runs["pgs_core0"]["times"], runs["pgs_core1"]["times"])]
        together = [max(a, b) for a, b in zip(runs["pgs_pair0"]["times"],
                                              runs["pgs_pair1"]["times"])]
        scaling.append("two serial multisphere/pgs runs at the same time, pinned to core 0 and "
                       "core 1: %s s, against %s s alone; two copies at once do %s times the work "
                       "of the faster core alone in the same time (2 x fast alone / slower "
                       "together: the host's caches and memory shared; 2 threads share one copy "
                       "of the data)" % (" / ".join("%.2f" % float(np.median(runs[k]["times"]))
                                                    for k in ("pgs_pair0", "pgs_pair1")),
                                         " / ".join("%.2f" % float(np.median(runs[k]["times"]))
                                                    for k in ("pgs_core0", "pgs_core1")),
                                         spread([2.0 * a / t for a, t in zip(alone, together)])))
    scaling += bounds(workdir, scene, runs)
    speedup = [a / t for a, t in zip(stock["times"], pgs)]
    moved = ([a / t for a, t in zip(stock["times"], runs["pgs_moved"]["times"])]
             if "pgs_moved" in runs else None)
    b0 = stock["bulk"]
    head = ("%s: %d clumps, %d spheres, %d steps of 5e-5 s, %d repeats"
            % (SCENES.get(scene, scene), b0["clumps"], b0["spheres"], stock["steps"], repeats))
    return head, "\n".join(lines), scaling, speedup, moved, busy


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workdir", default=".")
    p.add_argument("--nsteps", type=int, required=True)
    p.add_argument("--repeats", type=int, default=1)
    p.add_argument("--scenes", nargs="+", default=["bed", "rain"])
    p.add_argument("--out", required=True)
    p.add_argument("--tools", required=True, help="folder of plot_bed.py")
    args = p.parse_args()
    spec = importlib.util.spec_from_file_location("plot_bed", os.path.join(args.tools,
                                                                            "plot_bed.py"))
    tools = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tools)

    machine = "machine: %s, %d cores; %s" % (platform.processor() or platform.machine(),
                                             os.cpu_count(), datetime.date.today().isoformat())
    cores = []
    for when in ("start", "end"):
        path = os.path.join(args.workdir, "cross_core_%s.txt" % when)
        if os.path.exists(path):
            text = open(path).read().strip().replace("cross_core: ", "")
            cores.append("at the %s of the bench, %s" % (when, text))
    sections, headline, headline_moved, busy_scenes = [], [], [], []
    for scene in args.scenes:
        head, table, scaling, speedup, moved, busy = scene_table(tools, args.workdir, scene,
                                                                 args.repeats)
        if busy:
            busy_scenes.append(scene)
        print(head)
        print(table)
        for line in scaling:
            print(line)
        headline.append("%s %s" % (scene, spread(speedup)))
        if moved:
            headline_moved.append("%s %s" % (scene, spread(moved)))
        share = stock_contact_share(os.path.join(args.workdir, "log.%s_stock_1" % scene))
        bound = ""
        if share is not None and share < 1.0:
            bound = ("Stock spends %.1f %% of its serial loop here in pair gran and neighbour "
                     "lists (the part multisphere/pgs replaces; its `integrator movbed`, the "
                     "default, also replaces the clump integration, which LIGGGHTS times under "
                     "Modify with walls and gravity); replacing contacts alone could give at "
                     "most %.2fx serially (Amdahl)." % (100 * share, 1.0 / (1.0 - share)))
        text = "## Scene %s\n\n%s.\n\n%s\n\n" % (scene, head[0].upper() + head[1:], table)
        text += "".join("- %s\n" % line for line in scaling) + "\n"
        if bound:
            text += bound + "\n\n"
        profile = os.path.join(args.workdir, "profile_%s.txt" % scene)
        if os.path.exists(profile):
            text += ("Profile of the serial multisphere/pgs run (perf, self time):\n\n```\n%s```"
                     "\n\n" % open(profile).read())
        sections.append(text)

    result = "speedup_vs_stock_serial: " + ", ".join(headline)
    if busy_scenes:
        result += " (the host was busy during %s: not reliable)" % " and ".join(busy_scenes)
    with open(args.out, "w") as f:
        f.write("# DEM benchmark: fix multisphere/pgs against stock fix multisphere\n\n")
        f.write("Generated by `bench/dem_vs_stock/run.sh` (do not edit by hand).\n\n")
        f.write(machine + ".\n\n")
        if cores:
            f.write("Moving data between the two cores (bench/dem_vs_stock/cross_core.cpp: a "
                    "cache line there and back, reading 8 MB that this core or the other "
                    "core wrote just before, and reading 256 MB per core in sequence from memory "
                    "on one core and on both at once; the host places the virtual cores differently "
                    "over time, and threads that share arrays depend on it):\n\n")
            f.write("".join("- %s\n" % c for c in cores) + "\n")
        f.write("Speed ratios are loop times measured in the same command on the same machine, "
                "each repeat against the stock serial run of the same repeat (stock and movbed "
                "alternate); the figure is the median over repeats with the range in brackets. "
                "ns per sphere-step is the median loop time over steps x spheres (wall time, "
                "whatever the ranks and threads). The pairs of multisphere/pgs are the means over the "
                "thermo lines of f_ID[2], [3] and [7]: candidate pairs in the table, touching "
                "pairs, and pairs whose distance was tested (the others were apart and cannot "
                "have closed their gap). The bulk difference is the largest relative "
                "difference of bed height, solid fraction and mean kinetic energy from the stock "
                "serial run. On the settled bed N steps move little: the columns show that "
                "every run keeps the same bed (the settling itself is test "
                "styles.multisphere_pgs.bed_settled); on the raining scene they compare where "
                "the cloud came to rest and how fast it lost its energy.\n\n")
        f.write("".join(sections))
        if headline_moved:
            f.write("with keyword search moved (the default with history reset): "
                    + ", ".join(headline_moved) + "\n\n")
        f.write(result + " (history liggghts, the mode that gives stock's numbers; median over "
                "repeats, range in brackets)\n")
    if headline_moved:
        print("speedup_vs_stock_serial with search moved: " + ", ".join(headline_moved))
    print(result)


if __name__ == "__main__":
    main()
