#!/usr/bin/python3
"""Writes the LIGGGHTS clump templates of a gravel mixture from its grading curve.

The grading file (the one place where a user gives the mixture) lists nominal sizes and their mass
fractions; every size is made in every shape of --shapes (files of x y z r in units of the nominal
size D, as cases/packing/data/*.multisphere), the shapes sharing their size's mass equally. Writes

  templates.in   fix particletemplate/multisphere per size and shape (clump type 1, 2, ...), and
                 fix particledistribution/discrete 'pdd' with their mass fractions, for
                 fix insert/pack ... distributiontemplate pdd;
  classes.csv    type,size_mm,shape,nspheres,r_min_m,r_max_m,a_mm,b_mm,c_mm (what the
                 post-processing and cases/channel/run.sh read: sizes, the smallest and largest
                 sphere radius, and the clump's long, intermediate and short axes).

The nominal size D scales the shape file; the shapes of cases/packing/data span 0.93-0.98 D along
their long axis. The axes a >= b >= c are the clump's extents (max(x.n + r) - min(x.n - r) over its
spheres) along its principal axes (those of its sphere centres weighted by volume). b, the
intermediate axis, is what a sieve or a pebble count measures: the grain size of the bedload and
flow-resistance formulas (Wolman 1954, Trans. AGU 35, 951; Bunte & Abt 2001, USDA RMRS-GTR-74).

Usage: channel_templates.py GRADING --shapes a.multisphere b.multisphere ... --out DIR
       [--density 2650] [--path-prefix data/]
Grading file: '#' comments, then lines 'size_mm mass_fraction' (fractions sum to 1 within 1e-6).
"""
import argparse
import os
import sys

import numpy as np

# distinct primes above 10^4 for the LIGGGHTS random seeds of the templates and the distribution
PRIMES = [15485863, 15485867, 32452843, 32452867, 49979687, 49979693, 67867967, 67867979,
          86028121, 86028157, 104395301, 104395303, 122949823, 122949829, 141650939, 141650963,
          160481183, 160481219, 179424673, 179424691, 198491317, 198491329, 217645177, 217645199,
          236887691, 236887699, 256203161, 256203221, 275604541, 275604547, 295075147, 295075153]


def read_grading(path):
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            try:
                size, fraction = float(parts[0]), float(parts[1])
            except (IndexError, ValueError):
                sys.exit("%s:%d: expected 'size_mm mass_fraction', got '%s'" % (path, number, line))
            if not size > 0 or not 0 < fraction <= 1 or len(parts) != 2:
                sys.exit("%s:%d: size must be > 0 mm and the mass fraction in (0, 1], got '%s'"
                         % (path, number, line))
            rows.append((size, fraction))
    if not rows:
        sys.exit("%s: no 'size_mm mass_fraction' lines" % path)
    total = sum(f for _, f in rows)
    if abs(total - 1) > 1e-6:
        sys.exit("%s: the mass fractions sum to %.8g, not 1" % (path, total))
    if len({s for s, _ in rows}) != len(rows):
        sys.exit("%s: a size is listed twice" % path)
    return sorted(rows)


def read_shape(path):
    spheres = []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if len(line) == 4:
                spheres.append([float(v) for v in line])
    if not spheres:
        sys.exit("%s: no 'x y z r' lines" % path)
    return spheres


def axes(spheres):
    """The axes (a, b, c), a >= b >= c, of a clump of spheres [x, y, z, r] in its own units: its
    extents along the principal axes of its spheres' centres weighted by their volumes."""
    centre = np.array([s[:3] for s in spheres])
    radius = np.array([s[3] for s in spheres])
    weight = radius ** 3 / (radius ** 3).sum()
    offset = centre - weight @ centre
    _, vectors = np.linalg.eigh((offset * weight[:, None]).T @ offset)
    proj = centre @ vectors
    length = (proj + radius[:, None]).max(axis=0) - (proj - radius[:, None]).min(axis=0)
    return tuple(sorted((float(v) for v in length), reverse=True))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("grading")
    ap.add_argument("--shapes", nargs="+", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--density", type=float, default=2650.0)
    ap.add_argument("--path-prefix", default="data/",
                    help="folder of the shape files as the input script sees it")
    args = ap.parse_args()
    grading = read_grading(args.grading)
    shapes = [(os.path.splitext(os.path.basename(p))[0], read_shape(p)) for p in args.shapes]
    templates = [(size, fraction / len(shapes), name, spheres)
                 for size, fraction in grading for name, spheres in shapes]
    if len(templates) + 1 > len(PRIMES):
        sys.exit("channel_templates.py: at most %d templates (sizes x shapes), got %d"
                 % (len(PRIMES) - 1, len(templates)))
    os.makedirs(args.out, exist_ok=True)
    lines = ["# Written by tools/channel_templates.py from %s: %d sizes x %d shapes."
             % (os.path.basename(args.grading), len(grading), len(shapes)),
             "# Clump type k is template t<k>; classes.csv maps types to sizes."]
    for k, (size, _, name, spheres) in enumerate(templates, 1):
        lines.append("fix t%02d all particletemplate/multisphere %d atom_type 1 density constant %g "
                     "nspheres %d ntry 100000 spheres file %s%s.multisphere scale %.6g type %d"
                     % (k, PRIMES[k - 1], args.density, len(spheres), args.path_prefix, name,
                        size / 1000.0, k))
    weights = " ".join("t%02d %.8g" % (k, t[1]) for k, t in enumerate(templates, 1))
    lines.append("fix pdd all particledistribution/discrete %d %d %s"
                 % (PRIMES[len(templates)], len(templates), weights))
    with open(os.path.join(args.out, "templates.in"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(args.out, "classes.csv"), "w") as f:
        f.write("type,size_mm,shape,nspheres,r_min_m,r_max_m,a_mm,b_mm,c_mm\n")
        extents = {name: axes(spheres) for name, spheres in shapes}
        for k, (size, _, name, spheres) in enumerate(templates, 1):
            f.write("%d,%g,%s,%d,%.6g,%.6g,%.4g,%.4g,%.4g\n"
                    % (k, size, name, len(spheres), min(s[3] for s in spheres) * size / 1000.0,
                       max(s[3] for s in spheres) * size / 1000.0,
                       *(v * size for v in extents[name])))
    print("channel_templates.py: %d templates (%s mm x %s) in %s"
          % (len(templates), "/".join("%g" % s for s, _ in grading),
             "/".join(n for n, _ in shapes), args.out))


if __name__ == "__main__":
    main()
