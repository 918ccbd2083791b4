#!/usr/bin/env python3
"""Tables of bench/dem_vs_stock/sleep.sh: sleeping clumps against the full model, per scene.

Reads, in --workdir (sleep.sh's work folder/sleep), for each scene S, variant V (no, yes) and
repeat R: log.S_sleep_V_R, spheres_S_sleep_V_R.txt and ke_S_sleep_V_R.txt (scenes settle,
bed, rain), or the channel run folder channel_sleep_V_R (summary.json, log.flow); prints one
Markdown table per scene and writes them to --out.
"""
import argparse
import datetime
import filecmp
import importlib.util
import json
import os
import platform
import re

import numpy as np


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sleep_line(text):
    """(asleep, clumps, put to sleep, woken) of the last run's sleep line, or None."""
    m = re.findall(r"sleep: (\d+) of (\d+) clumps asleep at the end of the run; (\d+) put to "
                   r"sleep and (\d+) woken", text)
    return tuple(int(v) for v in m[-1]) if m else None


def relative(a, b):
    return "%+.2f %%" % (100.0 * (a / b - 1.0)) if b else "-"


def dem_scene(report, tools, workdir, scene, repeats, steps):
    """Rows for a DEM scene: loop times per repeat, speed-up, stages, clumps asleep, bulk."""
    runs = {}
    for v in ("no", "yes"):
        rs = []
        for r in range(1, repeats + 1):
            name = "%s_sleep_%s_%d" % (scene, v, r)
            log = os.path.join(workdir, "log." + name)
            t, procs, nsteps, atoms = report.loop_time(log)
            stages = report.stage_seconds(log) or {}
            b = report.bulk(tools, workdir, name)
            ke = np.loadtxt(os.path.join(workdir, "ke_%s.txt" % name), comments="#").reshape(-1, 2)
            timed = ke[-max(1, steps // 100):, 1]  # the rows of the timed steps
            rs.append({"t": t, "steps": nsteps, "atoms": atoms, "stages": stages, "bulk": b,
                       "ke_timed": float(timed.mean()), "ke_last": float(ke[-1, 1]),
                       "sleep": sleep_line(open(log).read()),
                       "spheres": os.path.join(workdir, "spheres_%s.txt" % name)})
        runs[v] = rs
    ratios = [a["t"] / b["t"] for a, b in zip(runs["no"], runs["yes"])]
    lines = ["| sleep | loop time (s), each repeat | speed-up | contacts + integrate + place (s) "
             "| clumps asleep at the end (put to sleep / woken in the run) | bed height (m) | "
             "solid fraction | mean KE of the timed steps (J) | KE at the end (J) | repeats "
             "identical |", "|" + "---|" * 10]
    ref = runs["no"][0]
    for v, rs in runs.items():
        first = rs[0]
        same = all(filecmp.cmp(first["spheres"], r["spheres"], shallow=False) for r in rs[1:])
        st = first["stages"]
        dem = sum(st.get(k, (0, 0))[1] for k in ("contacts", "integrate", "place spheres"))
        sl = first["sleep"]
        asleep = "%d of %d (%d / %d)" % sl if sl else "-"
        b, rb = first["bulk"], ref["bulk"]
        err = (lambda a, c: "%.4g" % a) if v == "no" else \
            (lambda a, c: "%.4g (%s)" % (a, relative(a, c)))
        lines.append("| %s | %s | %s | %.2f | %s | %s | %s | %s | %s | %s |" % (
            v, " / ".join("%.2f" % r["t"] for r in rs), "1" if v == "no" else report.spread(ratios),
            dem, asleep, err(b["height"], rb["height"]), err(b["fraction"], rb["fraction"]),
            err(first["ke_timed"], ref["ke_timed"]), err(first["ke_last"], ref["ke_last"]),
            "-" if len(rs) == 1 else "yes" if same else "no"))
    return ref, ratios, lines


def channel_scene(report, workdir, repeats, T):
    runs = {}
    for v in ("no", "yes"):
        rs = []
        for r in range(1, repeats + 1):
            folder = os.path.join(workdir, "channel_sleep_%s_%d" % (v, r))
            summary = json.load(open(os.path.join(folder, "summary.json")))
            log = open(os.path.join(folder, "log.flow")).read()
            loop = float(re.findall(r"Loop time of ([0-9.e+-]+) on", log)[-1])
            m = re.findall(r"seconds per stage \(largest over ranks / mean\): (.*)$", log, re.M)
            dem = 0.0
            if m:
                for item in m[-1].split(","):
                    dem += float(item.strip().rsplit(" ", 3)[3])
            rs.append({"per_s": loop / T, "dem_per_s": dem / T, "s": summary,
                       "sleep": sleep_line(log),
                       "clumps": open(os.path.join(folder, "post", "clumps.txt")).read()})
        runs[v] = rs
    ratios = [a["per_s"] / b["per_s"] for a, b in zip(runs["no"], runs["yes"])]
    ref = runs["no"][0]["s"]
    sizes = ref["sizes_mm"]
    lines = ["| sleep | wall s per simulated s, each repeat | speed-up | the fix's stages, s per "
             "simulated s | clumps asleep at the end (put to sleep / woken) | U/u* | h (m) | "
             + " | ".join("%g mm" % s for s in sizes) + " | all (kg/s/m) | repeats identical |",
             "|" + "---|" * (9 + len(sizes))]
    for v, rs in runs.items():
        s = rs[0]["s"]
        same = all(r["clumps"] == rs[0]["clumps"] for r in rs[1:])
        err = (lambda a, c: "%.3g" % a) if v == "no" else \
            (lambda a, c: "%.3g (%s)" % (a, relative(a, c)))
        sl = rs[0]["sleep"]
        lines.append("| %s | %s | %s | %.1f | %s | %s | %s | %s | %s | %s |" % (
            v, " / ".join("%.0f" % r["per_s"] for r in rs), "1" if v == "no" else report.spread(ratios),
            rs[0]["dem_per_s"], "%d of %d (%d / %d)" % sl if sl else "-",
            err(s["U_over_ustar"], ref["U_over_ustar"]), err(s["depth_m"], ref["depth_m"]),
            " | ".join(err(a, b) for a, b in zip(s["transport_kg_s_m"], ref["transport_kg_s_m"])),
            err(s["transport_total_kg_s_m"], ref["transport_total_kg_s_m"]),
            "-" if len(rs) == 1 else "yes" if same else "no"))
    return ratios, lines, runs["no"][0]["s"]["clumps"]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--workdir", required=True)
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--scenes", nargs="+", default=["settle", "bed", "rain", "channel"])
    p.add_argument("--nsteps", type=int, required=True)
    p.add_argument("--warmup", type=int, required=True)
    p.add_argument("--settle", type=float, required=True)
    p.add_argument("--T", type=float, required=True)
    p.add_argument("--np", type=int, required=True)
    p.add_argument("--options", required=True)
    p.add_argument("--report", required=True, help="bench/dem_vs_stock/report.py")
    p.add_argument("--tools", required=True, help="folder of plot_bed.py")
    p.add_argument("--out", required=True)
    a = p.parse_args()
    report = load(a.report, "report")
    tools = load(os.path.join(a.tools, "plot_bed.py"), "plot_bed")
    text = ["# DEM benchmark: sleeping clumps", "",
            "Generated by `bench/dem_vs_stock/sleep.sh` (do not edit by hand).", "",
            "machine: %s, %d cores; %s." % (platform.processor() or platform.machine(),
                                            os.cpu_count(), datetime.date.today().isoformat()),
            "",
            "fix multisphere/pgs (history reset, 1 rank, 1 thread unless said) without and with "
            "`%s` (docs/theory/clump_contacts.md, \"Sleeping clumps\"), in the same command, "
            "each scene %d times with the two alternating. Speed-up: loop time without sleep over "
            "loop time with it, per repeat (median and range). Results of the run with sleep "
            "against the run without it (first repeat): the bed height and solid fraction of the "
            "final spheres (bench/dem_vs_stock/report.py), the kinetic energy of the clumps "
            "(compute ke/multisphere, every 100 steps; sleeping clumps have none). A run with "
            "sleep is a different realization of the same chaotic granular flow: two "
            "realizations of a settled bed differ by up to 3 %% in mean clump height even "
            "without sleep (tests/regression/CMakeLists.txt, bed_settled)."
            % (a.options, a.repeats), ""]
    for scene in a.scenes:
        if scene == "channel":
            ratios, lines, clumps = channel_scene(report, a.workdir, a.repeats, a.T)
            text += ["## Scene channel", "",
                     "cases/channel (recirculating, the demo's bed of %d clumps, cells of 15 mm), "
                     "%g s of coupled flow from the same bed and log-law start, %d ranks. Wall time:"
                     " LIGGGHTS' loop time per simulated second; the fix's stages: the sum of its "
                     "stage line (mean over ranks). Transport: the mean over the second half of "
                     "the run (kg/s/m); U/u* and depth h of the last field. A few seconds of flow "
                     "leave the transport a matter of a few grains (docs/benchmarks/"
                     "channel_scene.md)." % (clumps, a.T, a.np), ""] + lines + [""]
            continue
        what = {"settle": "the bench bed (bench/dem_vs_stock/in.pack: 20 templates, 40-120 mm) "
                          "poured and settled for %g s from scratch; the loop time is the "
                          "settling run's" % a.settle,
                "bed": "the settled bed (bed.restart): %d warm-up steps, then %d timed steps"
                       % (a.warmup, a.nsteps),
                "rain": "the settled bed: %d warm-up steps, then the falling cloud of "
                        "in.rain_cloud (2 m/s) inserted above it: %d timed steps while it "
                        "lands on the bed" % (a.warmup, a.nsteps)}[scene]
        steps = a.nsteps if scene != "settle" else int(round(a.settle / 5e-5))
        ref, ratios, lines = dem_scene(report, tools, a.workdir, scene, a.repeats, steps)
        text += ["## Scene %s" % scene, "",
                 "%s; %d spheres at the end." % (what[0].upper() + what[1:], ref["atoms"]), ""] \
            + lines + [""]
    out = "\n".join(text)
    print(out)
    open(a.out, "w").write(out + "\n")


if __name__ == "__main__":
    main()
