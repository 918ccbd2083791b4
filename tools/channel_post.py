#!/usr/bin/python3
"""Post-processing of a movbed channel run (cases/channel): transport per size class, the bed
before and after, the flow over it, and bedload formulas at the measured bed shear stress.

Reads the run folder: post/clumps.txt (LIGGGHTS dump local of compute clump/local id type mass
xcm vcm, one snapshot per output interval), classes.csv (type -> nominal size and axes,
tools/channel_templates.py),
post/flow_<step>.h5 (fluid fields, cell centres, arrays [z][y][x]). Writes there

  transport.csv   t_s,size_mm,rate_kg_s_m: per size class and output interval, the mass of
                  gravel that crossed the measuring section x = --section (downstream positive)
                  per unit time and unit width;
  transport.png   rate per size against time, and the cumulative transported mass per size;
  bed.png         top view of the bed coloured by size (first and last snapshot), the surface
                  grain size map, bed elevation change, and the longitudinal bed and water
                  surface profile;
  flow.png        mean velocity profile over the depth with the fitted log law, and the Shields
                  number of each size against the critical range;
  summary.txt     the numbers printed: flow (depth, U, u*, U/u*, Froude), per-size transport
                  and Shields numbers, bedload formulas;
  summary.json    the same numbers for scripts (tests, benchmarks).

Crossings: a clump moving from x0 to x1 between two snapshots (less than half the box length,
the periodic image taken nearest) crosses the section floor((x1 - xs)/L) - floor((x0 - xs)/L)
times (signed), L the box length along x; its mass counts for each.

Grain sizes: a class is named by its nominal size (the templates' scale, about the long axis);
the formulas below take its sieve size D, the intermediate axis b of classes.csv averaged over the
class's shapes (which share its mass equally): b is what the sieves and pebble counts behind the
formulas measure (Wolman 1954; Bunte & Abt 2001, USDA RMRS-GTR-74). D50, D84 and D_sm are those of
the surface's sieve sizes.

Bedload formulas (R = rho_s/rho_w - 1, theta = tau_b/(rho_w R g D), q* = q_b/sqrt(R g D^3),
q_b the volumetric transport per unit width):
  Meyer-Peter & Mueller (1948): q* = 8 (theta - 0.047)^1.5;
  Wong & Parker (2006): q* = 3.97 (theta - 0.0495)^1.5 (both with the surface's median size);
  Wilcock & Crowe (2003), per size i with surface fraction F_i: W*_i = R g q_bi / (F_i u*^3)
  = 0.002 phi^7.5 for phi < 1.35, else 14 (1 - 0.894/sqrt(phi))^4.5, phi = tau_b/tau_ri,
  tau_ri = tau_rm (D_i/D_sm)^b, b = 0.67/(1 + exp(1.5 - D_i/D_sm)), tau*_rm = 0.036 (no sand),
  D_sm the geometric mean surface size.
(Wilcock, P. R., Crowe, J. C. 2003, J. Hydraul. Eng. 129, 120-128; Wong, M., Parker, G. 2006,
J. Hydraul. Eng. 132, 1159-1168; Meyer-Peter, E., Mueller, R. 1948, Proc. 2nd IAHR, 39-64.)
The flow: u* = sqrt(g h S) (steady uniform flow of depth h over the bed surface on slope S);
Ferguson (2007) U/u* = a1 a2 (h/D84) / sqrt(a1^2 + a2^2 (h/D84)^(5/3)), a1 = 6.5, a2 = 2.5
(J. Hydraul. Eng. 133, 1134); Keulegan (1938) U/u* = 6.25 + 5.75 log10(h/ks), ks = 2 D84; the
rough-bed log law u = (u*/kappa) ln((z - d)/z0) fitted to the mean profile above the roughness
(the water layers with z > z_bed + D84/2), kappa, z0 and the zero-plane displacement d fitted,
d within [z_bed - D84, z_bed + D84/2) (kappa against 0.41; fitting kappa and d, with d a
fraction of the roughness height, is the usual check of a simulated rough-bed profile). For
comparison it also prints the plain fit from z_bed up (d = z_bed, every layer).

Open flume (--open): clumps that vanish between snapshots must have been last seen within one
largest size + 0.1 m of the downstream end (else the run lost them: an error), and count as
left downstream; new ids count as fed. The log's thermo (log.flow: f_clumps[1], the clumps
deleted; f_fluid[7], f_fluid[8], the cumulative water inflow and outflow) gives the count
check and the discharge balance over the second half of the run.

Usage: channel_post.py RUN_FOLDER --slope S --dt DEM_STEP [--section XS] [--rho-s 2650] [--rho-w 1000]
       [--g 9.81] [--from T0] [--title TEXT] [--open]
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import numpy as np

KAPPA = 0.41


def read_classes(path):
    """{type: nominal size (mm)} and {nominal size: sieve size (mm), the mean b axis of its
    shapes}."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("channel_post.py: %s lists no clump types" % path)
    if "b_mm" not in rows[0]:
        sys.exit("channel_post.py: %s has no b_mm column (written by an older "
                 "tools/channel_templates.py: run it again)" % path)
    sizes = {int(r["type"]): float(r["size_mm"]) for r in rows}
    sieve = {}
    for size in set(sizes.values()):
        sieve[size] = float(np.mean([float(r["b_mm"]) for r in rows
                                     if float(r["size_mm"]) == size]))
    return sizes, sieve


def read_snapshots(path):
    """LIGGGHTS dump local of compute clump/local id type mass xcm(3) vcm(3): {step: array}."""
    snaps, box = {}, None
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            box = [[float(v) for v in lines[i + 5 + k].split()[:2]] for k in range(3)]
            rows = [lines[i + 9 + k].split() for k in range(n)]
            snaps[step] = np.array(rows, dtype=float).reshape(n, -1)
            i += 9 + n
        else:
            i += 1
    if not snaps:
        sys.exit("channel_post.py: no snapshots in %s" % path)
    return snaps, np.array(box)


def crossings(x0, x1, xs, length):
    step = x1 - x0
    step -= length * np.round(step / length)
    end = x0 + step
    return np.floor((end - xs) / length) - np.floor((x0 - xs) / length)


def surface_layer(snap, box, sizes, pixel):
    """Top view raster of --pixel m: per pixel, the size (mm) and top height (m) of the highest
    clump whose footprint (a disc of its nominal size, periodic in x and y) covers it."""
    (x0, x1), (y0, y1) = box[0], box[1]
    nx, ny = max(4, int(round((x1 - x0) / pixel))), max(2, int(round((y1 - y0) / pixel)))
    hx, hy = (x1 - x0) / nx, (y1 - y0) / ny
    size = np.array([sizes[int(t)] for t in snap[:, 1]]) / 1000.0
    top = snap[:, 5] + 0.5 * size  # the clump's top, taking its nominal size as its height
    height = np.full((ny, nx), np.nan)
    grain = np.full((ny, nx), np.nan)
    for k in np.argsort(top):  # higher clumps paint over lower ones
        r = 0.5 * size[k]
        i0, i1 = int(np.floor((snap[k, 3] - r - x0) / hx)), int(np.ceil((snap[k, 3] + r - x0) / hx))
        j0, j1 = int(np.floor((snap[k, 4] - r - y0) / hy)), int(np.ceil((snap[k, 4] + r - y0) / hy))
        ii, jj = np.meshgrid(np.arange(i0, i1 + 1), np.arange(j0, j1 + 1))
        inside = ((x0 + (ii + 0.5) * hx - snap[k, 3]) ** 2
                  + (y0 + (jj + 0.5) * hy - snap[k, 4]) ** 2) <= r * r
        height[jj[inside] % ny, ii[inside] % nx] = top[k]
        grain[jj[inside] % ny, ii[inside] % nx] = size[k] * 1000.0
    return height, grain


def surface_fractions(grain, classes):
    """Surface fractions by area of a top view (surface_layer's sizes): the share of the covered
    bins that each size covers."""
    shares = np.array([float(np.mean(grain[np.isfinite(grain)] == size)) for size in classes])
    return shares / max(shares.sum(), 1e-12)


def half_crossing(profile, z, level):
    """Height where `profile` (solid fraction against z, from the floor up) falls below `level`
    for the last time going up (the bed's top, not a thin layer at the floor), linearly
    interpolated between cell centres."""
    above = np.nonzero(profile >= level)[0]
    if len(above) == 0:
        return z[0]
    k = int(above[-1])
    if k == len(z) - 1:
        return z[k]
    return z[k] + (profile[k] - level) / (profile[k] - profile[k + 1]) * (z[k + 1] - z[k])


def bulk_fraction(solid, z, floor):
    """The bed's bulk solid fraction: the mean over the layers between 20 % and 70 % of the
    bed's top above the box floor (as tools/plot_bed.py), away from the floor's and the
    surface's layering (a grid that starts inside the bed, zrange, sees the same layers)."""
    top = z[solid > 0.05 * solid.max()].max()
    core = (z > floor + 0.2 * (top - floor)) & (z < floor + 0.7 * (top - floor))
    return solid[core].mean() if np.any(core) else solid.max()


def flow_profile(path, box, g, slope):
    """Horizontally averaged profiles and the flow numbers from one fluid field file."""
    import h5py
    with h5py.File(path, "r") as f:
        u = f["u"][:]
        frac = f["f"][:]
        alpha = f["alpha_s"][:]
        time = float(f.attrs["time"])
        # the grid's floor and cell height (fix movbed/fluid zrange: it may cover only part of
        # the box); files without them cover the box
        z_lo = float(f.attrs.get("lower_z", box[2][0]))
        dz = float(f.attrs.get("spacing_z", (box[2][1] - box[2][0]) / u.shape[0]))
    nz = u.shape[0]
    z = z_lo + (np.arange(nz) + 0.5) * dz
    solid = alpha.mean(axis=(1, 2))
    water = (frac * (1 - alpha)).mean(axis=(1, 2))
    bulk = bulk_fraction(solid, z, box[2][0])
    # bed surface: where the mean solid fraction falls through half of its bulk value
    z_bed = half_crossing(solid, z, 0.5 * bulk)
    z_surface = z_lo + (frac.mean(axis=(1, 2)) * dz).sum()  # water column height (water below)
    depth = z_surface - z_bed
    weight = frac * (1 - alpha)
    mean_u = (u * weight).sum(axis=(1, 2)) / np.maximum(weight.sum(axis=(1, 2)), 1e-12)
    q = (u * weight).mean(axis=(1, 2)).sum() * dz  # discharge per unit width, m^2/s
    above = z > z_bed
    q_above = ((u * weight).mean(axis=(1, 2)) * dz)[above].sum()
    return {"time": time, "z": z, "u": mean_u, "solid": solid, "water": water, "z_bed": z_bed,
            "z_surface": z_surface, "depth": depth, "q": q, "U": q_above / depth,
            "ustar": math.sqrt(g * depth * slope),
            "surface_x": z_lo + (frac.mean(axis=1) * dz).sum(axis=0),
            "bed_x": bed_by_x(alpha, z, bulk)}


def log_fit_from_bed(flow):
    """The log law u = (u*/kappa) ln((z - z_bed)/z0) fitted to every water layer between the bed
    surface and the water surface, u* = sqrt(g h S): (kappa, z0), or None with fewer than 3.
    Printed for comparison only: its lowest layer, whose distance to z_bed depends on where the
    bed surface falls in the grid (1 to 7 mm at 7.5 mm cells), sets most of its slope."""
    z, u = wet_layers(flow, flow["z_bed"])
    if len(z) < 3:
        return None
    slope, offset = np.polyfit(np.log(z - flow["z_bed"]), u, 1)
    if not slope > 0:
        return None
    return flow["ustar"] / slope, math.exp(-offset / slope)


def wet_layers(flow, z_min):
    """Heights and mean velocities of the layers mostly water (not air) with z_min < z < the
    water surface."""
    water = flow["water"] > 0.5 * (1 - flow["solid"])
    z, u = flow["z"][water], flow["u"][water]
    keep = (z > z_min) & (z < flow["z_surface"])
    return z[keep], u[keep]


def log_fit(flow, d84, below_maximum=False, steps=600):
    """The rough-bed log law u = (u*/kappa) ln((z - d)/z0), u* = sqrt(g h S), fitted to the
    water layers above the roughness (z > z_bed + D84/2, below the water surface; with
    below_maximum only those up to the fastest one, leaving out a velocity dip under the
    surface) with kappa, z0 and the zero-plane displacement d all fitted: d is scanned over
    [z_bed - D84, z_bed + D84/2) and, for each d, u is fitted linearly in ln(z - d); the d of
    least squared residual wins. Returns {kappa, z0, d, layers, d_at_edge} or None with fewer
    than 4 layers (three unknowns) or a non-rising profile."""
    z, u = wet_layers(flow, flow["z_bed"] + 0.5 * d84)
    if below_maximum and len(z):
        fastest = int(np.argmax(u))
        z, u = z[:fastest + 1], u[:fastest + 1]
    if len(z) < 4:
        return None
    d = flow["z_bed"] + d84 * (np.arange(steps) / steps * 1.5 - 1.0)  # [z_bed - D84, + D84/2)
    x = np.log(z[None, :] - d[:, None])  # [d][layer]
    xm, um = x.mean(axis=1), u.mean()
    sxx = ((x - xm[:, None]) ** 2).sum(axis=1)
    slope = ((x - xm[:, None]) * (u - um)[None, :]).sum(axis=1) / sxx
    offset = um - slope * xm
    residual = ((u[None, :] - offset[:, None] - slope[:, None] * x) ** 2).sum(axis=1)
    best = int(np.argmin(residual))
    if not slope[best] > 0:
        return None
    return {"kappa": flow["ustar"] / slope[best], "z0": math.exp(-offset[best] / slope[best]),
            "d": float(d[best]), "layers": len(z), "d_at_edge": best in (0, steps - 1)}


def bed_by_x(alpha, z, bulk):
    column = alpha.mean(axis=1)  # [z][x]
    return np.array([half_crossing(column[:, i], z, 0.5 * bulk) for i in range(column.shape[1])])


def wilcock_crowe(tau, sizes_m, fractions, rho_w, big_r, g):
    d_sm = math.exp(sum(f * math.log(d) for d, f in zip(sizes_m, fractions)))
    tau_rm = 0.036 * rho_w * big_r * g * d_sm
    ustar = math.sqrt(tau / rho_w)
    out = []
    for d, f in zip(sizes_m, fractions):
        b = 0.67 / (1 + math.exp(1.5 - d / d_sm))
        phi = tau / (tau_rm * (d / d_sm) ** b)
        w = 0.002 * phi ** 7.5 if phi < 1.35 else 14 * (1 - 0.894 / math.sqrt(phi)) ** 4.5
        out.append(w * f * ustar ** 3 / (big_r * g))  # q_bi, m^2/s
    return out


# in.channel's thermo_style: step time f_fluid[2] [16] [10] [12] [7] [8] f_clumps[1] cpu
# (LIGGGHTS cuts the header's names to 8 characters, so the columns go by position)
THERMO = {"Time": 1, "f_fluid[7]": 6, "f_fluid[8]": 7, "f_clumps[1]": 8}


def read_thermo(path):
    """The thermo rows of a LIGGGHTS log (all runs' rows under their header): {name: array}
    for the THERMO columns."""
    cols, rows = None, []
    with open(path) as f:
        for line in f:
            words = line.split()
            if words and words[0] == "Step":
                cols = words
            elif cols and len(words) == len(cols):
                try:
                    rows.append([float(w) for w in words])
                except ValueError:
                    cols = None
    if not rows:
        return {}
    data = np.array(rows)
    if data.shape[1] <= max(THERMO.values()):
        return {}
    return {c: data[:, k] for c, k in THERMO.items()}


def open_flume_lines(run, args, classes, removed, fed, n_removed, n_fed, t, n_first, n_last,
                     width, record):
    """The open flume's gravel and water accounts, and the checks on them (also into record)."""
    record.update({"clumps_first": n_first, "clumps_fed": n_fed, "clumps_left": n_removed,
                   "accounted": n_first + n_fed - n_removed == n_last})
    lines = ["open flume: %d clumps at the start, %d fed, %d left downstream, %d now (%s)"
             % (n_first, n_fed, n_removed, n_last,
                "every clump accounted for" if n_first + n_fed - n_removed == n_last
                else "MISMATCH")]
    thermo = read_thermo(os.path.join(run, "log.flow"))
    deleted = thermo.get("f_clumps[1]")
    if deleted is not None and len(deleted):
        lines.append("fix multisphere/pgs deleted %d clumps (lost delete), the snapshots saw %d "
                     "leave (the last ones may have left after the last snapshot)"
                     % (deleted[-1], n_removed))
        record["clumps_deleted"] = int(deleted[-1])
    span = max(t[-1] - t[0], 1e-12)
    lines.append("| size (mm) | left downstream (kg/s/m) | fed (kg/s/m) |")
    lines.append("|---|---|---|")
    for c, size in enumerate(classes):
        lines.append("| %g | %.4g | %.4g |" % (size, removed[c] / span / width,
                                              fed[c] / span / width))
    inflow, outflow, time = (thermo.get(k) for k in ("f_fluid[7]", "f_fluid[8]", "Time"))
    if inflow is not None and outflow is not None and time is not None and len(time) > 2:
        t0 = args.t0 if args.t0 is not None else time[0] + 0.5 * (time[-1] - time[0])
        sel = time >= t0
        if sel.sum() >= 2:
            dt = time[sel][-1] - time[sel][0]
            q_in = (inflow[sel][-1] - inflow[sel][0]) / dt
            q_out = (outflow[sel][-1] - outflow[sel][0]) / dt
            lines.append("water over t >= %.2f s: inflow %.5g m^3/s, outflow %.5g m^3/s, "
                         "outflow/inflow %.4f" % (time[sel][0], q_in, q_out,
                                                  q_out / q_in if q_in > 0 else float("nan")))
            record.update({"inflow_m3_s": q_in, "outflow_m3_s": q_out})
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--slope", type=float, required=True)
    ap.add_argument("--dt", type=float, required=True, help="DEM time step (s)")
    ap.add_argument("--section", type=float, default=None, help="x of the section (m; default mid)")
    ap.add_argument("--rho-s", type=float, default=2650.0)
    ap.add_argument("--rho-w", type=float, default=1000.0)
    ap.add_argument("--g", type=float, default=9.81)
    ap.add_argument("--from", dest="t0", type=float, default=None,
                    help="start of the averaging window (s of flow; default half the run)")
    ap.add_argument("--title", default="movbed channel")
    ap.add_argument("--open", action="store_true",
                    help="open flume: clumps may leave downstream and be fed upstream")
    args = ap.parse_args()
    run = args.run
    sizes, sieve_of = read_classes(os.path.join(run, "classes.csv"))
    snaps, box = read_snapshots(os.path.join(run, "post", "clumps.txt"))
    dt = args.dt
    steps = sorted(snaps)
    length, width = box[0][1] - box[0][0], box[1][1] - box[1][0]
    xs = args.section if args.section is not None else box[0][0] + 0.5 * length
    classes = sorted(set(sizes.values()))
    sieve = [sieve_of[c] for c in classes]  # sieve size of each class, mm
    t = np.array([(s - steps[0]) * dt for s in steps])
    rates = np.zeros((len(steps) - 1, len(classes)))
    removed = np.zeros(len(classes))  # kg that left downstream (open), per size
    fed = np.zeros(len(classes))      # kg fed upstream (open), per size
    n_removed = n_fed = 0
    margin = max(classes) / 1000.0 + 0.1  # how far from the outlet a leaving clump was last seen
    for k in range(1, len(steps)):
        a, b = snaps[steps[k - 1]], snaps[steps[k]]
        ia = {int(i): r for r, i in enumerate(a[:, 0])}
        ib = {int(i) for i in b[:, 0]}
        common = [(ia[int(i)], r) for r, i in enumerate(b[:, 0]) if int(i) in ia]
        if not args.open and (len(common) != len(a) or len(common) != len(b)):
            sys.exit("channel_post.py: clumps differ between steps %d and %d (%d and %d clumps): "
                     "the recirculating channel keeps every clump" % (steps[k - 1], steps[k],
                                                                      len(a), len(b)))
        for r in range(len(a)):  # gone: must have left over the downstream end
            if int(a[r, 0]) in ib:
                continue
            if a[r, 3] < box[0][1] - margin:
                sys.exit("channel_post.py: clump %d vanished between steps %d and %d at x = "
                         "%.3f m, away from the outlet (x = %.3f m): lost, not removed"
                         % (a[r, 0], steps[k - 1], steps[k], a[r, 3], box[0][1]))
            removed[classes.index(sizes[int(a[r, 1])])] += a[r, 2]
            n_removed += 1
        for r in range(len(b)):  # new: fed
            if int(b[r, 0]) not in ia:
                fed[classes.index(sizes[int(b[r, 1])])] += b[r, 2]
                n_fed += 1
        ra, rb = np.array([c[0] for c in common]), np.array([c[1] for c in common])
        n = crossings(a[ra, 3], b[rb, 3], xs, length)
        span = t[k] - t[k - 1]
        for c, size in enumerate(classes):
            sel = np.array([sizes[int(ty)] == size for ty in b[rb, 1]])
            rates[k - 1, c] = (n[sel] * b[rb, 2][sel]).sum() / (span * width)
    t_mid = 0.5 * (t[1:] + t[:-1])
    with open(os.path.join(run, "transport.csv"), "w") as f:
        f.write("t_s,size_mm,rate_kg_s_m\n")
        for k in range(len(t_mid)):
            for c, size in enumerate(classes):
                f.write("%.4f,%g,%.6g\n" % (t[k + 1], size, rates[k, c]))
    t0 = args.t0 if args.t0 is not None else 0.5 * t[-1]
    window = t_mid >= t0
    if not window.any():
        window = np.ones_like(t_mid, dtype=bool)
    mean_rate = rates[window].mean(axis=0) if len(t_mid) else np.zeros(len(classes))

    # the bed surface before and after
    pixel = min(classes) / 1000.0 / 6
    h0, g0 = surface_layer(snaps[steps[0]], box, sizes, pixel)
    h1, g1 = surface_layer(snaps[steps[-1]], box, sizes, pixel)
    fractions, fractions_start = surface_fractions(g1, classes), surface_fractions(g0, classes)

    # the flow, from the last field file
    fields = sorted(glob.glob(os.path.join(run, "post", "flow_*.h5")))
    flow = flow_profile(fields[-1], box, args.g, args.slope) if fields else None
    big_r = args.rho_s / args.rho_w - 1
    lines = ["%s: %d clumps, %d snapshots over %.2f s of flow, section x = %.3f m"
             % (args.title, len(snaps[steps[-1]]), len(steps), t[-1], xs)]
    if flow:
        tau = args.rho_w * flow["ustar"] ** 2
        d84 = np.interp(0.84, np.cumsum(fractions), np.array(sieve)) / 1000.0
        rel = flow["depth"] / d84
        ferguson = 6.5 * 2.5 * rel / math.sqrt(6.5 ** 2 + 2.5 ** 2 * rel ** (5.0 / 3.0))
        keulegan = 6.25 + 5.75 * math.log10(flow["depth"] / (2 * d84))
        fit, fit_from_bed = log_fit(flow, d84), log_fit_from_bed(flow)
        fit_below_max = log_fit(flow, d84, below_maximum=True)
        lines += ["flow at t = %.2f s: bed surface z = %.4f m, water surface z = %.4f m, depth h = "
                  "%.4f m, q = %.4g m^2/s, U = %.3f m/s, u* = sqrt(g h S) = %.4f m/s, tau_b = %.2f "
                  "Pa, U/u* = %.2f (Ferguson 2007: %.2f, Keulegan ks = 2 D84: %.2f; surface "
                  "D84 = %.1f mm, sieve size), Froude %.2f"
                  % (flow["time"], flow["z_bed"], flow["z_surface"], flow["depth"], flow["q"],
                     flow["U"], flow["ustar"], tau, flow["U"] / flow["ustar"], ferguson, keulegan,
                     d84 * 1000, flow["U"] / math.sqrt(args.g * flow["depth"]))]
        if fit:
            lines.append("log law u = (u*/kappa) ln((z - d)/z0) fitted to the %d layers above the "
                         "roughness (z > z_bed + D84/2; u* = sqrt(g h S); kappa, z0 and d fitted): "
                         "kappa = %.3f (von Karman 0.41), d = z_bed %+.1f mm%s, z0 = %.2g m"
                         % (fit["layers"], fit["kappa"], (fit["d"] - flow["z_bed"]) * 1000,
                            " (at the edge of its range [-D84, +D84/2))" if fit["d_at_edge"]
                            else "", fit["z0"]))
        else:
            lines.append("log law above the roughness: no fit (fewer than 4 water layers above "
                         "z_bed + D84/2, or no rising profile)")
        if fit_below_max:
            lines.append("for comparison, the same fit up to the fastest layer only (%d layers; "
                         "without a velocity dip under the surface): kappa = %.3f, d = z_bed "
                         "%+.1f mm" % (fit_below_max["layers"], fit_below_max["kappa"],
                                       (fit_below_max["d"] - flow["z_bed"]) * 1000))
        if fit_from_bed:
            lines.append("for comparison, the log law fitted from the bed surface up (d = z_bed, "
                         "every layer; ill-conditioned): kappa = %.3f, z0 = %.2g m" % fit_from_bed)
        # U/u* of every field file: whether the flow has reached its equilibrium
        history = []
        for path in fields:
            f_k = flow if path == fields[-1] else flow_profile(path, box, args.g, args.slope)
            fit_k = fit if path == fields[-1] else log_fit(f_k, d84)
            history.append((f_k["time"], f_k["U"] / f_k["ustar"],
                            fit_k["kappa"] if fit_k else float("nan")))
        lines.append("U/u* over time (s: U/u*): " + ", ".join("%.2f: %.2f" % h[:2]
                                                              for h in history))
        lines.append("kappa fitted above the roughness over time (s: kappa; the surface D84 of "
                     "the last snapshot): " + ", ".join("%.2f: %.3f" % (h[0], h[2])
                                                        for h in history))
        sizes_m = [s / 1000.0 for s in sieve]
        wc = wilcock_crowe(tau, sizes_m, fractions, args.rho_w, big_r, args.g)
        d50 = np.interp(0.5, np.cumsum(fractions), np.array(sieve)) / 1000.0
        theta50 = tau / (args.rho_w * big_r * args.g * d50)
        scale = math.sqrt(big_r * args.g * d50 ** 3) * args.rho_s  # q* -> kg/s/m
        mpm = 8 * max(theta50 - 0.047, 0) ** 1.5 * scale
        wp = 3.97 * max(theta50 - 0.0495, 0) ** 1.5 * scale
    lines.append("")
    lines.append("| size (mm) | sieve size (mm) | surface fraction | Shields number | "
                 "transport (kg/s/m) | Wilcock-Crowe (kg/s/m) |")
    lines.append("|---|---|---|---|---|---|")
    for c, size in enumerate(classes):
        theta = tau / (args.rho_w * big_r * args.g * sieve[c] / 1000.0) if flow else float("nan")
        lines.append("| %g | %.1f | %.3f | %.4f | %.4g | %s |" % (
            size, sieve[c], fractions[c], theta, mean_rate[c],
            "%.4g" % (wc[c] * args.rho_s) if flow else "-"))
    total = mean_rate.sum()
    lines.append("| all | | 1 | %s | %.4g | %s |" % (
        "%.4f (D50)" % theta50 if flow else "-", total,
        "%.4g" % (sum(wc) * args.rho_s) if flow else "-"))
    lines.append("")
    lines.append("surface fractions by area, first -> last snapshot (sorting): " + ", ".join(
        "%g mm %.3f -> %.3f" % (size, fractions_start[c], fractions[c])
        for c, size in enumerate(classes)))
    if flow:
        lines.append("")
        lines.append("mixture at the surface D50 = %.1f mm (sieve size): Meyer-Peter & Mueller "
                     "%.4g kg/s/m, Wong & Parker %.4g kg/s/m; measured %.4g kg/s/m (mean over "
                     "t >= %.2f s)"
                     % (d50 * 1000, mpm, wp, total, t0))
    record = {"sizes_mm": classes, "sieve_mm": sieve,
              "transport_kg_s_m": [float(v) for v in mean_rate],
              "transport_total_kg_s_m": float(total), "from_s": float(t0),
              "clumps": len(snaps[steps[-1]]), "duration_s": float(t[-1]),
              "surface_fractions_start": [float(v) for v in fractions_start]}
    if flow:
        record.update({"depth_m": flow["depth"], "z_bed_m": flow["z_bed"], "U_m_s": flow["U"],
                       "ustar_m_s": flow["ustar"],
                       "U_over_ustar": flow["U"] / flow["ustar"], "ferguson": ferguson,
                       "keulegan": keulegan, "d84_m": float(d84), "d50_m": float(d50),
                       "tau_b_Pa": tau, "mpm_kg_s_m": mpm,
                       "wong_parker_kg_s_m": wp, "wilcock_crowe_kg_s_m": [float(v) * args.rho_s
                                                                          for v in wc],
                       "surface_fractions": [float(v) for v in fractions],
                       "kappa_fit": fit["kappa"] if fit else None,
                       "kappa_fit_d_m": fit["d"] if fit else None,
                       "kappa_fit_layers": fit["layers"] if fit else 0,
                       "kappa_fit_from_bed": fit_from_bed[0] if fit_from_bed else None,
                       "kappa_fit_below_maximum": fit_below_max["kappa"] if fit_below_max
                       else None,
                       "U_over_ustar_history": [[float(a), float(b)] for a, b, _ in history],
                       "kappa_fit_history": [[float(a), float(k)] for a, _, k in history]})
    if args.open:
        lines += [""] + open_flume_lines(run, args, classes, removed, fed, n_removed, n_fed, t,
                                         len(snaps[steps[0]]), len(snaps[steps[-1]]), width,
                                         record)
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(run, "summary.txt"), "w") as f:
        f.write(text + "\n")
    with open(os.path.join(run, "summary.json"), "w") as f:
        json.dump(record, f, indent=1)
    plot(run, args, t, t_mid, rates, classes, sieve, (h0, g0, h1, g1), box, flow,
         fit if flow else None)


def plot(run, args, t, t_mid, rates, classes, sieve, surface, box, flow, fit):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colours = plt.cm.viridis(np.linspace(0, 0.9, len(classes)))
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    for c, size in enumerate(classes):
        ax[0].step(t[1:], rates[:, c], where="pre", color=colours[c], label="%g mm" % size)
        dt = np.diff(t)
        ax[1].plot(t[1:], np.cumsum(rates[:, c] * dt), color=colours[c], label="%g mm" % size)
    ax[0].set_xlabel("t (s of flow)")
    ax[0].set_ylabel("transport rate (kg/s/m)")
    ax[0].set_title("transport across x = section, per size")
    ax[1].set_xlabel("t (s of flow)")
    ax[1].set_ylabel("cumulative transported mass (kg/m)")
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "transport.png"), dpi=120)
    plt.close(fig)

    h0, g0, h1, g1 = surface
    extent = [box[0][0], box[0][1], box[1][0], box[1][1]]
    fig, ax = plt.subplots(2, 2, figsize=(12, 6))
    vmin, vmax = min(classes), max(classes)
    for a, grid, title in ((ax[0, 0], g0, "surface grain size, start (mm)"),
                           (ax[0, 1], g1, "surface grain size, end (mm)")):
        im = a.imshow(grid, origin="lower", extent=extent, vmin=vmin, vmax=vmax, cmap="viridis")
        a.set_title(title)
        a.set_xlabel("x (m)")
        a.set_ylabel("y (m)")
        fig.colorbar(im, ax=a)
    change = (h1 - h0) * 1000
    lim = np.nanmax(np.abs(change)) if np.isfinite(change).any() else 1
    im = ax[1, 0].imshow(change, origin="lower", extent=extent, cmap="RdBu", vmin=-lim, vmax=lim)
    ax[1, 0].set_title("bed surface change, end - start (mm)")
    ax[1, 0].set_xlabel("x (m)")
    fig.colorbar(im, ax=ax[1, 0])
    ax[1, 1].plot([box[0][0], box[0][1]], [np.nanmean(h1)] * 2, "k:",
                  label="mean top of the surface grains")
    if flow:
        x = np.linspace(box[0][0], box[0][1], len(flow["bed_x"]), endpoint=False)
        x += 0.5 * (x[1] - x[0])
        ax[1, 1].plot(x, flow["surface_x"], "b-", label="water surface")
        ax[1, 1].plot(x, flow["bed_x"], "k-", label="bed surface (half the bulk solid fraction)")
        ax[1, 1].set_ylim(0, box[2][1])
    ax[1, 1].legend(fontsize=8)
    ax[1, 1].set_title("longitudinal profile (averaged over y), end")
    ax[1, 1].set_xlabel("x (m)")
    ax[1, 1].set_ylabel("z (m)")
    fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "bed.png"), dpi=120)
    plt.close(fig)

    if not flow:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    water = flow["water"] > 0.5 * (1 - flow["solid"])  # layers mostly water (not air)
    z, u = flow["z"][water], flow["u"][water]
    wet = (z > flow["z_bed"]) & (z < flow["z_surface"])
    ax[0].plot(u, z, "ko-", ms=3, label="movbed, horizontal mean of the water")
    ax[0].axhline(flow["z_bed"], color="brown", ls="--", label="bed surface")
    ax[0].axhline(flow["z_surface"], color="b", ls="--", label="water surface")
    if wet.sum() >= 2:
        # log law u = u*/kappa ln((z - z_bed + z0') / z0'), z0' fitted with u* = sqrt(g h S)
        zz = z[wet] - flow["z_bed"]
        z0 = np.exp(np.mean(np.log(zz) - KAPPA * u[wet] / flow["ustar"]))
        zf = np.linspace(max(z0, 1e-4), flow["depth"], 50)
        ax[0].plot(flow["ustar"] / KAPPA * np.log(zf / z0), zf + flow["z_bed"], "r-",
                   label="log law, u* = sqrt(ghS), z0 = %.2g m" % z0)
    if fit:
        # the fit above the roughness, drawn over the layers it was fitted to and down to d + z0
        zf = np.linspace(fit["d"] + fit["z0"], flow["z_surface"], 80)
        ax[0].plot(flow["ustar"] / fit["kappa"] * np.log((zf - fit["d"]) / fit["z0"]), zf, "m--",
                   label="log law fitted above z_bed + D84/2: kappa = %.2f, d = z_bed %+.0f mm"
                   % (fit["kappa"], (fit["d"] - flow["z_bed"]) * 1000))
        ax[0].axhline(fit["d"], color="m", ls=":", lw=0.8, label="zero-plane displacement d")
    ax[0].set_xlabel("u (m/s)")
    ax[0].set_ylabel("z (m)")
    ax[0].set_title("velocity profile, t = %.2f s" % flow["time"])
    ax[0].legend(fontsize=8)
    big_r = args.rho_s / args.rho_w - 1
    tau = args.rho_w * flow["ustar"] ** 2
    theta = [tau / (args.rho_w * big_r * args.g * s / 1000.0) for s in sieve]
    ax[1].bar(["%g (%.0f)" % (c, s) for c, s in zip(classes, sieve)], theta, color=colours)
    ax[1].axhspan(0.03, 0.06, color="grey", alpha=0.3, label="critical range 0.03-0.06")
    ax[1].set_xlabel("size (mm; its sieve size D in brackets)")
    ax[1].set_ylabel("Shields number tau_b / (rho R g D)")
    ax[1].legend()
    fig.suptitle(args.title)
    fig.tight_layout()
    fig.savefig(os.path.join(run, "flow.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
