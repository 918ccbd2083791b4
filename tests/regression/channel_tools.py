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
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
