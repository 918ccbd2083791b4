#!/usr/bin/env python3
"""Run a clump test scene with several configurations and compare them per clump.

Each --case NAME:NP:key=value,key=value runs the scene (a LIGGGHTS input in --inputs) with
movbed in the shared working folder, as  mpiexec -np NP movbed -in SCRIPT -var tag NAME
-var key value ...  (the key `script` instead replaces --script for this case, and the key
`switches` gives movbed's own command-line switches, e.g. switches=-comm liggghts); the scene
dumps `compute clump/local` rows to clumps_NAME.txt (columns given by --columns). Cases run in
the order given, so a later case may read a restart file that an earlier one wrote (scenes are
set up by one serial run that writes a restart, since parallel insertion differs by rank).

Checks (each may be repeated):
  --agree A=B:RTOL[:LAST_STEP]   every clump and snapshot (up to LAST_STEP): for each vector
        (xcm, vcm, omega, ...), max |a - b| over clumps <= RTOL * max(|a|, |b|) over clumps
        (values below 1e-9 SI, e.g. a spin that should be zero, count as 1e-9); where both
        cases wrote sphere_ke_NAME.txt (fix print rows: step, then values computed from the
        spheres' own v and omega), every row agrees within RTOL too
  --conserve A:RTOL              rotational energy 1/2 w.L and |L| of every clump (columns
        omega, angmom) stay within RTOL of their first value
  --restitution A:E:RTOL[:EPS]   clump 1 approaching a wall along z: |v_z after / v_z before|
        is within RTOL of E; EPS (default 0) compares the kinetic energy ratio instead
  --bulk A=B:RTOL                mean clump height (last snapshot), solid fraction of the bed
        between 1/4 and 1 of that height (spheres_NAME.txt, union of spheres) and the mean of
        the kinetic-energy history ke_NAME.txt agree within RTOL
  --report A=B                   the same bulk measures printed (INFO), not checked: for
        comparisons between different contact models
  --expect A:REGEX               the screen output of case A contains REGEX
  --reject A:REGEX               the screen output of case A does not contain REGEX
  --same A=B:REGEX               the screen outputs of A and B both contain REGEX, with the same
        captured groups at every match (e.g. LIGGGHTS' count of neighbour-list builds)
Numbers are printed; the exit status is 1 if any check fails.
"""
import argparse
import importlib.util
import os
import re
import shutil
import subprocess
import sys

import numpy as np

WIDTH = {"id": 1, "type": 1, "nspheres": 1, "mass": 1, "xcm": 3, "vcm": 3, "omega": 3,
         "angmom": 3, "quat": 4, "fcm": 3, "torque": 3}


def read_clumps(path, columns):
    """{step: {id: {field: np.array}}} from a dump local of compute clump/local."""
    offsets, k = {}, 0
    for name in columns:
        offsets[name] = (k, k + WIDTH[name])
        k += WIDTH[name]
    snaps = {}
    with open(path) as f:
        blocks = f.read().split("ITEM: TIMESTEP\n")[1:]
    for block in blocks:
        lines = block.splitlines()
        step = int(lines[0])
        start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
        rows = {}
        for line in lines[start:]:
            if not line.strip():
                continue
            v = np.array([float(x) for x in line.split()])
            rows[int(v[offsets["id"][0]])] = {n: v[a:b] for n, (a, b) in offsets.items()}
        snaps[step] = rows
    return snaps


def run_case(args, name, np_, settings):
    script = dict(settings).get("script", args.script)
    switches = dict(settings).get("switches", "").split()
    cmd = [args.mpiexec, "-np", str(np_)] + args.mpiexec_flags.split() + [args.movbed] + \
        switches + ["-in", script, "-log", "log.%s" % name, "-var", "tag", name]
    for key, value in settings:
        if key not in ("script", "switches"):
            cmd += ["-var", key, value]
    proc = subprocess.run(cmd, cwd=args.workdir, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, errors="replace",
                          timeout=args.timeout)
    if proc.returncode != 0:
        sys.exit("FAIL: case %s exited with %d\n%s\n%s" % (name, proc.returncode, " ".join(cmd),
                                                         proc.stdout[-5000:]))
    return proc.stdout


def read_rows(path):
    """The numeric rows of a fix print file (comments skipped), or None if it is absent."""
    if not os.path.exists(path):
        return None
    return np.loadtxt(path, comments="#", ndmin=2)


def check_agree(spec, data, columns, workdir):
    pair, rest = spec.split(":", 1)
    a, b = pair.split("=")
    parts = rest.split(":")
    rtol = float(parts[0])
    last = int(parts[1]) if len(parts) > 1 else None
    A, B = data[a], data[b]
    worst = {n: 0.0 for n in columns if n not in ("id", "type", "nspheres")}
    # snapshots before the first clump is inserted hold none in either case: nothing to compare
    steps = [s for s in sorted(A)
             if s in B and (last is None or s <= last) and (A[s] or B[s])]
    if len(steps) < 2:
        return False, "%s: fewer than 2 common snapshots" % spec
    for s in steps:
        if set(A[s]) != set(B[s]):
            return False, "%s: different clumps at step %d" % (spec, s)
        for n in worst:
            va = np.array([A[s][i][n] for i in sorted(A[s])])
            vb = np.array([B[s][i][n] for i in sorted(A[s])])
            scale = max(np.abs(va).max(), np.abs(vb).max(), 1e-9)
            worst[n] = max(worst[n], np.abs(va - vb).max() / scale)
    rows_a, rows_b = (read_rows(os.path.join(workdir, "sphere_ke_%s.txt" % n)) for n in (a, b))
    if rows_a is not None and rows_b is not None:
        if rows_a.shape != rows_b.shape or not np.array_equal(rows_a[:, 0], rows_b[:, 0]):
            return False, "%s: sphere_ke files have different rows" % spec
        scale = np.maximum(np.maximum(np.abs(rows_a[:, 1:]), np.abs(rows_b[:, 1:])), 1e-9)
        worst["sphere energies (%d rows)" % len(rows_a)] = float(
            (np.abs(rows_a[:, 1:] - rows_b[:, 1:]) / scale).max())
    ok = all(w <= rtol for w in worst.values())
    text = ", ".join("%s %.1e" % (n, w) for n, w in worst.items())
    return ok, "agree %s over %d snapshots (steps %d..%d, %d clumps): %s (tolerance %.0e)" % (
        pair, len(steps), steps[0], steps[-1], len(A[steps[0]]), text, rtol)


def check_conserve(spec, data):
    name, rtol = spec.split(":")
    rtol = float(rtol)
    snaps = data[name]
    steps = sorted(snaps)
    worst_e = worst_l = 0.0
    for i in snaps[steps[0]]:
        e0 = 0.5 * np.dot(snaps[steps[0]][i]["omega"], snaps[steps[0]][i]["angmom"])
        l0 = np.linalg.norm(snaps[steps[0]][i]["angmom"])
        for s in steps:
            r = snaps[s][i]
            worst_e = max(worst_e, abs(0.5 * np.dot(r["omega"], r["angmom"]) - e0) / e0)
            worst_l = max(worst_l, abs(np.linalg.norm(r["angmom"]) - l0) / l0)
    ok = worst_e <= rtol and worst_l <= rtol
    return ok, "conserve %s over steps %d..%d: energy drift %.2e, |L| drift %.2e (tolerance %.0e)" % (
        name, steps[0], steps[-1], worst_e, worst_l, rtol)


def check_restitution(spec, data):
    parts = spec.split(":")
    name, e_in, rtol = parts[0], float(parts[1]), float(parts[2])
    energy = len(parts) > 3 and parts[3] == "energy"
    snaps = data[name]
    steps = sorted(snaps)
    body = sorted(snaps[steps[0]])[0]
    v_in = snaps[steps[0]][body]["vcm"]
    v_out = snaps[steps[-1]][body]["vcm"]
    if energy:
        e = float(np.dot(v_out, v_out) / np.dot(v_in, v_in))
        ok = abs(e - 1.0) <= rtol
        return ok, "kinetic energy ratio of %s after/before impact %.9f (|1 - ratio| <= %.0e)" % (
            name, e, rtol)
    e = -v_out[2] / v_in[2]
    ok = abs(e - e_in) <= rtol * e_in and v_out[2] > 0
    return ok, "restitution of %s: %.6f for input e = %g (within %.0f %%)" % (
        name, e, e_in, 100 * rtol)


def load_bed_tools(root):
    spec = importlib.util.spec_from_file_location("plot_bed", os.path.join(root, "tools",
                                                                            "plot_bed.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def bulk(tools, workdir, name, snaps):
    """Bulk measures that average over many clumps (robust to the chaos of single grains)."""
    last = snaps[max(snaps)]
    height = float(np.mean([row["xcm"][2] for row in last.values()]))
    bounds, names, s = tools.read_dump(os.path.join(workdir, "spheres_%s.txt" % name))
    col = {n: i for i, n in enumerate(names)}
    x, y, z, r = (s[:, col[k]] for k in ("x", "y", "z", "radius"))
    zc, phi = tools.solid_fraction_profile(x, y, z, r, bounds, 0.0025, 0.002)
    band = (zc >= 0.25 * height) & (zc <= height)
    ke = np.loadtxt(os.path.join(workdir, "ke_%s.txt" % name), comments="#").reshape(-1, 2)
    return {"mean clump height": height, "solid fraction": float(phi[band].mean()),
            "mean kinetic energy": float(ke[:, 1].mean())}


def check_bulk(spec, tools, workdir, data):
    pair, rtol = spec.split(":")
    rtol = float(rtol)
    a, b = pair.split("=")
    A, B = bulk(tools, workdir, a, data[a]), bulk(tools, workdir, b, data[b])
    diffs = {k: abs(A[k] - B[k]) / abs(A[k]) for k in A}
    ok = all(d <= rtol for d in diffs.values())
    text = ", ".join("%s %.4g vs %.4g (%.2f %%)" % (k, A[k], B[k], 100 * diffs[k]) for k in A)
    return ok, "bulk %s: %s (tolerance %.1f %%)" % (pair, text, 100 * rtol)


def report_bulk(spec, tools, workdir, data):
    a, b = spec.split("=")
    A, B = bulk(tools, workdir, a, data[a]), bulk(tools, workdir, b, data[b])
    return ", ".join("%s %.4g vs %.4g (%.2f %%)" % (k, A[k], B[k], 100 * abs(A[k] - B[k]) /
                                                      abs(A[k])) for k in A)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--movbed", required=True)
    p.add_argument("--mpiexec", required=True)
    p.add_argument("--mpiexec-flags", default="")
    p.add_argument("--inputs", required=True, help="folder with the scene and its data files")
    p.add_argument("--script", required=True)
    p.add_argument("--workdir", default=".")
    p.add_argument("--columns", default="id,xcm,vcm,omega")
    p.add_argument("--case", action="append", required=True, help="NAME:NP:key=value,key=value")
    p.add_argument("--agree", action="append", default=[])
    p.add_argument("--conserve", action="append", default=[])
    p.add_argument("--restitution", action="append", default=[])
    p.add_argument("--bulk", action="append", default=[])
    p.add_argument("--report", action="append", default=[])
    p.add_argument("--expect", action="append", default=[])
    p.add_argument("--reject", action="append", default=[])
    p.add_argument("--same", action="append", default=[])
    p.add_argument("--timeout", type=float, default=900)
    args = p.parse_args()
    columns = args.columns.split(",")

    os.makedirs(args.workdir, exist_ok=True)
    for f in os.listdir(args.inputs):
        shutil.copy(os.path.join(args.inputs, f), args.workdir)
    data, screens = {}, {}
    for case in args.case:
        name, np_, settings = (case.split(":", 2) + [""])[:3]
        pairs = [kv.split("=", 1) for kv in settings.split(",") if kv]
        screens[name] = run_case(args, name, int(np_), pairs)
        path = os.path.join(args.workdir, "clumps_%s.txt" % name)
        if os.path.exists(path):
            data[name] = read_clumps(path, columns)

    results = []
    results += [check_agree(s, data, columns, args.workdir) for s in args.agree]
    results += [check_conserve(s, data) for s in args.conserve]
    results += [check_restitution(s, data) for s in args.restitution]
    if args.bulk or args.report:
        tools = load_bed_tools(os.path.dirname(os.path.dirname(os.path.dirname(
            os.path.abspath(__file__)))))
        results += [check_bulk(s, tools, args.workdir, data) for s in args.bulk]
        for spec in args.report:
            print("INFO: bulk %s (not checked): %s" % (spec, report_bulk(spec, tools, args.workdir,
                                                                          data)))
    for spec in args.expect:
        name, rx = spec.split(":", 1)
        found = re.search(rx, screens[name], re.M) is not None
        results.append((found, "output of %s %s /%s/" % (name, "contains" if found else
                                                           "lacks", rx)))
    for spec in args.reject:
        name, rx = spec.split(":", 1)
        found = re.search(rx, screens[name], re.M) is not None
        results.append((not found, "output of %s %s /%s/" % (name, "contains" if found else
                                                             "lacks", rx)))
    for spec in args.same:
        names, rx = spec.split(":", 1)
        a, b = names.split("=")
        got = {n: re.findall(rx, screens[n], re.M) for n in (a, b)}
        ok = bool(got[a]) and got[a] == got[b]
        results.append((ok, "/%s/ in %s: %s, in %s: %s" % (rx, a, got[a], b, got[b])))
    for ok, text in results:
        print(("PASS: " if ok else "FAIL: ") + text)
    if not results:
        sys.exit("FAIL: no checks given")
    if not all(ok for ok, _ in results):
        sys.exit(1)


if __name__ == "__main__":
    main()
