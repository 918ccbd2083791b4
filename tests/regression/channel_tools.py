#!/usr/bin/python3
"""Checks of the channel's grain sizes (issue 12): tools/channel_templates.py writes each
template's axes a >= b >= c (classes.csv a_mm, b_mm, c_mm) and tools/channel_post.py takes a size's
sieve size as the mean b over its shapes.

- The shapes whose axes their files state exactly (cases/packing/data: the rod 0.98 : 0.45 : 0.45,
  the disc 0.96 : 0.80 : 0.45, the block 0.94 : 0.80 : 0.64 of the nominal size D, their spheres'
  extents along the box axes, which are their principal axes) come out so to the 4 digits that
  classes.csv keeps (5e-4 relative), at every size of the grading.
- The irregular shape (no symmetry, no stated axes): a >= b >= c > 0 and a <= D.
- channel_post.read_classes: the sieve size of a size is the mean of its shapes' b; a classes.csv
  without the axes (an older channel_templates.py) stops with a message naming b_mm.
- channel_post.log_fit (the flow resistance check's kappa) recovers a made rough-bed log law's
  kappa and zero-plane displacement wherever the bed surface falls in the grid, and gives no fit
  with fewer than 4 layers above the roughness.
- cases/channel/run.sh stops with its own message, before it runs anything, on a FROM= that is
  not a folder and on FROM= together with SKIP_SETUP=1 (two different beds asked for).
Usage: channel_tools.py --work DIR
"""
import argparse
import csv
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import channel_post  # noqa: E402

STATED = {"rod": (0.98, 0.45, 0.45), "disc": (0.96, 0.80, 0.45), "block": (0.94, 0.80, 0.64)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", default=".")
    args = ap.parse_args()
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    grading = os.path.join(work, "grading.txt")
    with open(grading, "w") as f:
        f.write("# a test grading\n30 0.3\n45 0.4\n60 0.3\n")
    shapes = [os.path.join(ROOT, "cases", "packing", "data", "%s.multisphere" % n)
              for n in ("rod", "disc", "block", "irregular")]
    subprocess.run([sys.executable, os.path.join(ROOT, "tools", "channel_templates.py"), grading,
                    "--out", work, "--shapes"] + shapes, check=True)
    rows = list(csv.DictReader(open(os.path.join(work, "classes.csv"))))
    failed = False
    for r in rows:
        size = float(r["size_mm"])
        got = tuple(float(r[k]) / size for k in ("a_mm", "b_mm", "c_mm"))
        if r["shape"] in STATED:
            ok = all(abs(g - s) <= 5e-4 * s for g, s in zip(got, STATED[r["shape"]]))
        else:
            ok = got[0] >= got[1] >= got[2] > 0 and got[0] <= 1.0
        print("%s: %s %g mm: a/D, b/D, c/D = %.4f %.4f %.4f%s"
              % ("ok" if ok else "FAIL", r["shape"], size, *got,
                 " (stated %.2f %.2f %.2f)" % STATED[r["shape"]] if r["shape"] in STATED else ""))
        failed |= not ok
    sizes, sieve = channel_post.read_classes(os.path.join(work, "classes.csv"))
    for size, d in sorted(sieve.items()):
        mean_b = sum(float(r["b_mm"]) for r in rows if float(r["size_mm"]) == size) / 4
        ok = abs(d - mean_b) <= 1e-12 * mean_b and d < size
        print("%s: %g mm gravel, sieve size %.2f mm (the mean b of its 4 shapes)"
              % ("ok" if ok else "FAIL", size, d))
        failed |= not ok
    old = os.path.join(work, "classes_old.csv")
    with open(old, "w") as f:
        f.write("type,size_mm,shape,nspheres,r_min_m,r_max_m\n1,30,rod,5,0.0057,0.00675\n")
    proc = subprocess.run([sys.executable, "-c", "import sys; sys.path.insert(0, %r); "
                           "import channel_post; channel_post.read_classes(%r)"
                           % (os.path.join(ROOT, "tools"), old)],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ok = proc.returncode != 0 and "b_mm" in proc.stdout
    print("%s: a classes.csv without the axes stops: %s" % ("ok" if ok else "FAIL",
                                                           proc.stdout.strip()))
    failed |= not ok
    run_sh = os.path.join(ROOT, "cases", "channel", "run.sh")
    for env, expected in (({"FROM": os.path.join(work, "no_such_run")}, "is not a folder"),
                          ({"FROM": work, "SKIP_SETUP": "1"}, "exclude each other")):
        proc = subprocess.run([run_sh, os.path.join(work, "run_sh_errors")],
                              env=dict(os.environ, **env), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
        ok = proc.returncode != 0 and expected in proc.stdout
        print("%s: run.sh with %s stops: %s" % ("ok" if ok else "FAIL", " ".join(
            "%s=%s" % kv for kv in env.items()), proc.stdout.strip()))
        failed |= not ok
    failed |= check_log_fit()
    sys.exit(1 if failed else 0)


def check_log_fit():
    """channel_post.log_fit on made profiles: a rough-bed log law (kappa 0.41, d = z_bed + 12 mm,
    z0 = 2 mm) above the roughness and a linear rise within it, on 7.5 mm layers, with the bed
    surface placed 1 mm and 6.5 mm below a layer centre (where the plain fit from z_bed up is
    ill-conditioned). The fit must give kappa to 1 % and d to 1 mm; with three layers above
    z_bed + D84/2 it must give no fit."""
    import numpy as np
    failed = False
    d84, ustar, dz = 0.0373, 0.2, 0.0075
    for offset in (0.001, 0.0065):
        z = 0.0375 + (np.arange(32) + 0.5) * dz
        z_bed = z[10] - offset
        z_surface = z_bed + 0.115
        d, z0 = z_bed + 0.012, 0.002
        top = z_bed + 0.5 * d84
        u_top = ustar / 0.41 * np.log((top - d) / z0)
        u = np.where(z > top, ustar / 0.41 * np.log(np.maximum(z - d, 1e-9) / z0),
                     u_top * np.clip((z - z_bed + 0.02) / (top - z_bed + 0.02), 0, 1))
        flow = {"z": z, "u": u, "water": np.where(z < z_surface, 1.0, 0.0),
                "solid": np.where(z < z_bed, 0.6, 0.0), "z_bed": z_bed,
                "z_surface": z_surface, "ustar": ustar}
        fit = channel_post.log_fit(flow, d84)
        plain = channel_post.log_fit_from_bed(flow)
        ok = (fit is not None and abs(fit["kappa"] / 0.41 - 1) <= 0.01
              and abs(fit["d"] - d) <= 0.001 and not fit["d_at_edge"])
        print("%s: log_fit, bed surface %.1f mm below a layer centre: kappa %s, d = z_bed %s "
              "(made with 0.41, +12 mm; the plain fit from z_bed up gives %.3f)"
              % ("ok" if ok else "FAIL", offset * 1000, "%.4f" % fit["kappa"] if fit else "-",
                 "%+.2f mm" % ((fit["d"] - z_bed) * 1000) if fit else "-", plain[0]))
        failed |= not ok
        flow["z_surface"] = z[z > top][2] + 1e-6  # three layer centres above the roughness
        flow["water"] = np.where(z < flow["z_surface"], 1.0, 0.0)
        few = channel_post.wet_layers(flow, top)[0]
        fit = channel_post.log_fit(flow, d84)
        ok = fit is None and len(few) < 4
        print("%s: log_fit with %d layers above z_bed + D84/2 gives %s"
              % ("ok" if ok else "FAIL", len(few), "no fit" if fit is None else fit))
        failed |= not ok
    return failed


if __name__ == "__main__":
    main()
