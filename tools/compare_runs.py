#!/usr/bin/env python3
"""Field-by-field difference of two fix movbed/fluid runs written with the same `output` step.

For every output step present in both folders (prefix_<step>.h5), prints the largest
difference of u, v, w (relative to the largest speed of the first run at that step) and of the
volume fraction f (absolute), and writes them as CSV. Used by bench/reproducibility/run.sh
(np1 against np2, and np1 against np1 with a round-off perturbation of the input).

Usage: compare_runs.py DIR_A DIR_B --prefix dam [--csv out.csv]
"""
import argparse
import glob
import os
import re
import sys

import h5py
import numpy as np


def steps(folder, prefix):
    found = {}
    for path in glob.glob(os.path.join(folder, prefix + "_*.h5")):
        m = re.search(r"_(\d+)\.h5$", path)
        if m:
            found[int(m.group(1))] = path
    return found


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--prefix", required=True)
    p.add_argument("--csv")
    args = p.parse_args()
    sa, sb = steps(args.a, args.prefix), steps(args.b, args.prefix)
    common = sorted(set(sa) & set(sb))
    if not common:
        sys.exit("compare_runs.py: no common output steps of %s_*.h5 in %s and %s"
                 % (args.prefix, args.a, args.b))
    rows = []
    for step in common:
        with h5py.File(sa[step], "r") as fa, h5py.File(sb[step], "r") as fb:
            speed = np.sqrt(sum(np.asarray(fa[c]) ** 2 for c in "uvw")).max()
            du = max(np.abs(np.asarray(fa[c]) - np.asarray(fb[c])).max() for c in "uvw")
            df = np.abs(np.asarray(fa["f"]) - np.asarray(fb["f"])).max()
        rows.append((step, du / speed if speed > 0 else du, df))
    if args.csv:
        with open(args.csv, "w") as out:
            out.write("step,du_rel,df\n")
            for r in rows:
                out.write("%d,%.3e,%.3e\n" % r)
    for r in rows:
        print("%d %.3e %.3e" % r)


if __name__ == "__main__":
    main()
