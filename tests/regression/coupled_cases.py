#!/usr/bin/python3
"""Particle-fluid coupling (fix movbed/fluid couple) through movbed input scripts, as a user runs
them (issue 8). Each case prints its numbers; a failed check exits non-zero with the reason.

  archimedes  tests/regression/inputs/in.archimedes, --kind sphere (nve/sphere) or clump
              (multisphere/pgs), at rest in still water with --n cells per 20 mm: the vertical
              fluid force at set-up and after the run equals rho_w g V within --limit (V: the
              sphere's, or the clump's exact volume from its mass), and the largest fluid
              velocity stays below --umax m/s (the particle, held by a density of 1e10 kg/m^3,
              itself moves at about 1e-7 m/s by the end).
  bed         a bed of gravel clumps settled under its submerged weight (DEM only), flooded and
              coupled under full gravity for --time s: no clump moves more than --limit times the
              smallest nominal size, and the largest fluid velocity stays below --umax m/s.
  rod_floor   tests/regression/inputs/in.rod_floor: a 40 mm rod lying on the floor of still water
              (touching it with its middle sphere, free to roll about its axis), off the grid's
              symmetry, D/dx = 4, for --time s: its centre stays within --limit times its
              nominal size of where it landed. The buoyancy has no torque about the clump's
              centroid; the virtual fluid's weight applied at the centroid of each face's solid
              keeps the discrete one at the quadrature's error (coupler.solid_fraction); with
              the face centres as its arms the rod rolled 3.9 mm in 1 s, at up to 7.6 mm/s.
  settling    cases/settling_sphere/run.sh --case at --n cells per diameter: the peak settling
              velocity within --limit of ten Cate et al.'s measured u_max
              (tests/reference/tencate2002_settling.csv).
  shear       a neutrally buoyant sphere in the middle of a plane Couette flow (walls moving at
              +-U, periodic in x and y) at low Reynolds number: its spin equals half the shear
              rate within --limit (Stokes flow: a torque-free sphere turns with the fluid).
  momentum    a sphere moving through a fully periodic box of fluid, with gravity: the momentum
              of fluid and particle changes by the weight of both times the elapsed time, to
              --limit relative (the coupling exchanges momentum; it creates none).
  restart     the couple scene (a clump falling from the air into water) run for 2 x --steps
              straight and as --steps + restart + --steps (LIGGGHTS write_restart with the fix's
              pending forces, and the fluid's own restart file): the clump's state equal bit for
              bit at 1 rank, within --limit at another rank count (--np-read). At 2 ranks and
              more, LIGGGHTS reads the restart into another local order of the spheres, and
              stock fix multisphere (like multisphere/pgs, kept bit-identical to it) sums the
              sphere forces onto the clump in that order, so the continued run may differ by
              round-off (measured: 1.3e-16 relative after 2000 + 2000 steps): there the same
              restart is also run with stock fix multisphere, and both must give the same clump
              bit for bit, and differ from the straight run by at most --roundoff (relative).
  hard        the couple scene as --variant: drop (a 2650 kg/m^3 clump of 80 mm falls from the
              air into water, cells of 10 mm), d4 (a 40 mm clump, 4 cells per nominal size: the
              seed's resolution), cross (a clump thrown along x through a periodic x axis,
              crossing the x = 0 rank border and the periodic border while it settles). Checks:
              the run completes, the clump's speed stays below --vmax m/s, the water volume
              keeps its budget to --limit, and with --np 2 the clump's path equals the 1-rank
              run's within --agree (relative).
  channel     the demo's channel (cases/channel/run.sh: the bed of 1,100 clumps, here settled
              for only 0.05 s so that it still moves, flooded, Smagorinsky LES, THINC) for its
              first two coupling intervals (every 40: the bed ends at step 667, the fluid
              advances at steps 680 and 720, compared there) at 1 rank and, from the same
              bed, at 2: the clumps' velocities and the fluid's velocity field agree within
              --agree relative to the largest speed (the pressure tolerance, 1e-10 relative
              residual, is what the rank counts may differ by).
  channel_physics
              cases/channel/run.sh as a user runs it (--setup recirculating or open, --time s
              of flow, --np ranks), checked against the published relations the case README
              quotes (tools/channel_post.py has the formulas and citations): the mean velocity
              U/u* within 20 % of Ferguson (2007), and the rough-bed log law fitted to the
              mean velocity profile above the roughness (kappa, z0 and the zero-plane
              displacement d fitted: channel_post.log_fit) with a von Karman constant within
              20 % of 0.41 (--fixed: the
              bed held at rest; --worked T: worked by T s of the moving bed's flow first);
              the recirculating flume's bedload within a factor of 2 of Meyer-Peter &
              Mueller (1948) or Wong & Parker (2006) at the measured bed shear stress; the water
              volume kept to 1e-10 relative (recirculating) or the outflow within 1 % of the
              inflow over the second half (open); every clump in the box, left downstream or
              fed (the post-processing stops on a clump lost elsewhere).
"""
import argparse
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
INPUTS = os.path.join(HERE, "inputs")
sys.path.insert(0, os.path.join(ROOT, "tools"))
sys.path.insert(0, HERE)
from fluid_cases import fail_if, run, water_summary  # noqa: E402
import settling_sphere  # noqa: E402

G = 9.81


def thermo(out, columns):
    """Rows of the thermo output that have `columns` numbers and start with a step."""
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) != columns or not parts[0].isdigit():
            continue
        try:
            rows.append([float(x) for x in parts])
        except ValueError:
            continue
    return np.array(rows)


def archimedes(args):
    bad = False
    work = os.path.join(args.work, "archimedes_%s_n%g" % (args.kind, args.n))
    if args.kind == "clump":
        run(args, os.path.join(INPUTS, "in.archimedes.setup"), 1, {}, work, copy=INPUTS)
    out = run(args, os.path.join(INPUTS, "in.archimedes"), args.np,
              {"kind": args.kind, "n": args.n, "pairstyle": "none"}, work, copy=INPUTS)
    rows = thermo(out, 7)  # step time fx fy fz umax z
    if args.kind == "sphere":
        volume = math.pi / 6 * 0.02 ** 3
    else:
        volume = last_snapshot(os.path.join(work, "clump_mass.txt"))[0, 1] / 1e10  # mass / rho
    weight = 1000.0 * G * volume
    for label, row in (("set-up", rows[0]), ("end", rows[-1])):
        ratio = row[4] / weight
        bad |= fail_if(not abs(ratio - 1) <= args.limit, "%s, %s (t = %g s): vertical fluid force"
                       " / (rho_w g V) = %.5f (limit 1 +- %g; horizontal %.1e N)"
                       % (args.kind, label, row[1], ratio, args.limit, math.hypot(row[2], row[3])))
    umax = rows[:, 5].max()
    bad |= fail_if(not umax <= args.umax, "%s: largest fluid velocity %.2e m/s (limit %.0e)"
                   % (args.kind, umax, args.umax))
    return bad


def clump_snapshots(path):
    """{step: rows sorted by id} of a dump local (compute clump/local rows, id first)."""
    snaps = {}
    for block in open(path).read().split("ITEM: TIMESTEP\n")[1:]:
        lines = block.splitlines()
        start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")) + 1
        rows = [[float(x) for x in l.split()] for l in lines[start:] if l.strip()]
        if rows:
            rows = np.array(rows)
            snaps[int(lines[0])] = rows[np.argsort(rows[:, 0])]
    return snaps


def last_snapshot(path):
    snaps = clump_snapshots(path)
    return snaps[max(snaps)]


def bed(args):
    work = os.path.join(args.work, "bed_np%d" % args.np)
    run(args, os.path.join(INPUTS, "in.bed_flooded.setup"), 1, {}, work, copy=INPUTS)
    watch = args.time or 1.0
    variables = {"T": watch}
    if args.zrange:  # the watching fluid only between these heights (fix movbed/fluid zrange)
        variables["zrange"] = "zrange " + args.zrange
        variables["procs"] = "* * 1"
    out = run(args, os.path.join(INPUTS, "in.bed_flooded"), args.np, variables, work)
    start = last_snapshot(os.path.join(work, "bed_start.txt"))  # id xcm(3) vcm(3) mass
    end = last_snapshot(os.path.join(work, "bed_end.txt"))
    moved = np.linalg.norm(end[:, 1:4] - start[:, 1:4], axis=1)
    d_min = 0.040  # m, the smallest nominal clump size of the bed
    watched = thermo(out, 5)  # step time fz umax balance, both runs
    watched = watched[watched[:, 1] >= watched[-1, 1] - watch - 1e-9]
    buoyancy = 1000.0 * G * start[:, 7].sum() / 2650.0
    print("bed: %d clumps, watched %g s in still water: largest displacement %.2e m (clump %d), "
          "mean %.2e m; vertical fluid force %.5g N = %.4f x rho_w g V of the clumps"
          % (len(start), watch, moved.max(), start[moved.argmax(), 0], moved.mean(),
             watched[-1, 2], watched[-1, 2] / buoyancy))
    bad = fail_if(not moved.max() <= args.limit * d_min, "no clump moves more than %g D (%.1e m)"
                  % (args.limit, args.limit * d_min))
    if args.buoyancy > 0:  # Archimedes: the still water lifts the bed by its weight of water
        bad |= fail_if(not abs(watched[-1, 2] / buoyancy - 1.0) <= args.buoyancy,
                       "vertical fluid force within %g of rho_w g V" % args.buoyancy)
    umax = watched[:, 3].max()
    bad |= fail_if(not umax <= args.umax, "largest fluid velocity (water and air) %.2e m/s "
                   "(limit %.0e)" % (umax, args.umax))
    return bad


def rod_floor(args):
    work = os.path.join(args.work, "rod_floor_np%d" % args.np)
    os.makedirs(work, exist_ok=True)
    shutil.copy(os.path.join(INPUTS, "rod.multisphere"), work)
    watch = args.time or 1.0
    run(args, os.path.join(INPUTS, "in.rod_floor"), args.np, {"T": watch}, work)
    snaps = clump_snapshots(os.path.join(work, "rod.txt"))  # id xcm(3) vcm(3)
    steps = sorted(s for s in snaps if len(snaps[s]))
    path = np.array([snaps[s][0] for s in steps])
    landed = path[1, 1:4]  # 0.05 s: after the landing (the insertion's overlap with the floor)
    moved = np.linalg.norm(path[1:, 1:4] - landed, axis=1).max()
    speed = np.linalg.norm(path[1:, 4:7], axis=1).max()
    d = 0.040  # m, the rod's nominal size
    print("rod on the floor: %d snapshots over %g s, largest displacement %.3e m (%.4f D), "
          "largest speed %.2e m/s" % (len(steps), watch, moved, moved / d, speed))
    return fail_if(not moved <= args.limit * d, "the rod stays within %g D (%.1e m) of where it "
                   "landed" % (args.limit, args.limit * d))


def settling(args):
    out_dir = os.path.join(args.work, "settling_%s_n%g_np%d" % (args.case_name, args.n, args.np))
    env = dict(os.environ, MOVBED=args.movbed, NP=str(args.np))
    if args.time > 0:
        env["T"] = str(args.time)
    r = subprocess.run([os.path.join(ROOT, "cases", "settling_sphere", "run.sh"), args.case_name,
                        "%g" % args.n, out_dir], env=env, capture_output=True, text=True,
                       errors="replace")
    if r.returncode != 0:
        sys.stdout.write(r.stdout[-3000:] + r.stderr[-3000:])
        raise SystemExit("FAIL: cases/settling_sphere/run.sh exited with %d" % r.returncode)
    print(r.stdout.strip().splitlines()[-2])
    t, w = np.genfromtxt(os.path.join(out_dir, "velocity.csv"), delimiter=",", skip_header=1).T
    u_max = settling_sphere.reference()[args.case_name]["u_max"]
    error = w.max() / u_max - 1
    return fail_if(not abs(error) <= args.limit, "%s at D/dx = %g, %d rank(s): peak velocity %.5f "
                   "m/s against the measured %.4f m/s (ten Cate et al. 2002): %+.2f %% (limit "
                   "%.0f %%)" % (args.case_name, args.n, args.np, w.max(), u_max, 100 * error,
                                 100 * args.limit))


def shear(args):
    work = os.path.join(args.work, "shear_n%g_np%d" % (args.n, args.np))
    U, H = 0.01, 0.04
    out = run(args, os.path.join(INPUTS, "in.shear"), args.np,
              {"n": args.n, "U": U, "H": H, "T": args.time or 4.0}, work, copy=INPUTS)
    rows = thermo(out, 5)  # step time omega_y x umax
    half_shear = 0.5 * 2 * U / H
    ratio = rows[-1, 2] / half_shear
    change = abs(rows[-1, 2] - rows[-2, 2]) / half_shear
    bad = fail_if(not abs(ratio - 1) <= args.limit, "sphere in shear, D/dx = %g, %d rank(s): spin "
                  "%.5f rad/s = %.4f x half the shear rate (limit 1 +- %g; change over the last "
                  "output interval %.1e)" % (args.n, args.np, rows[-1, 2], ratio, args.limit,
                                             change))
    bad |= fail_if(not change <= 0.1 * args.limit, "the spin is steady")
    return bad


def momentum(args):
    work = os.path.join(args.work, "momentum_np%d" % args.np)
    out = run(args, os.path.join(INPUTS, "in.momentum"), args.np, {"T": args.time or 0.2}, work,
              copy=INPUTS)
    rows = thermo(out, 12)  # step time p(3) fluid(3) force(3) interval, every interval
    dt = (rows[1, 1] - rows[0, 1]) / (rows[1, 0] - rows[0, 0])
    pending = rows[:, 8:11] * rows[:, 11:12]
    pending[1:] += 0.5 * dt * rows[:-1, 8:11]  # the next half kick still uses the last force
    total = rows[:, 2:5] + rows[:, 5:8] + pending
    # from the first full interval on (the set-up force was not taken from the fluid)
    change = np.abs(total[1:] - total[1]).max() / np.linalg.norm(rows[0, 2:5])
    given = np.linalg.norm(rows[-1, 2:5] - rows[0, 2:5]) / np.linalg.norm(rows[0, 2:5])
    return fail_if(not change <= args.limit, "periodic box, %d rank(s), %d intervals: the particle "
                   "gave %.0f %% of its momentum to the fluid; fluid + particle momentum changed "
                   "by %.1e of it (limit %.0e)" % (args.np, len(rows) - 1, 100 * given, change,
                                                  args.limit))


def restart(args):
    """The couple scene (a clump falling from the air into water) for 2 x --steps DEM steps straight,
    and as --steps + restart + --steps (the second half at --np-read ranks)."""
    work = os.path.join(args.work, "restart_np%d_%d" % (args.np, args.np_read or args.np))
    steps = args.steps
    run(args, os.path.join(INPUTS, "in.couple.setup"), 1, {"pairstyle": "gran"}, work,
        copy=INPUTS)

    def continued(fix, options, tag):
        """Straight and restarted runs with clump fix `fix`: the last clump states."""
        common = {"clumpfix": fix, "options": options}
        run(args, os.path.join(INPUTS, "in.couple"), args.np,
            dict(common, tag=tag + "straight", steps=2 * steps), work)
        run(args, os.path.join(INPUTS, "in.couple"), args.np,
            dict(common, tag=tag + "first", steps=steps, to=tag + "half.restart",
                 extra="restart %d %srs" % (steps, tag)), work)
        run(args, os.path.join(INPUTS, "in.couple"), args.np_read or args.np,
            dict(common, tag=tag + "second", steps=steps, **{"from": tag + "half.restart"},
                 extra="read_restart %srs_%010d.h5" % (tag, steps)), work)
        return (last_snapshot(os.path.join(work, "clumps_%sstraight.txt" % tag)),
                last_snapshot(os.path.join(work, "clumps_%ssecond.txt" % tag)))

    a, b = continued("multisphere/pgs", "history liggghts", "")
    diff = np.abs(a - b).max() / np.abs(a[:, 1:]).max()
    np_read = args.np_read or args.np
    if np_read != args.np:
        return fail_if(not diff <= args.limit, "coupled restart written at %d ranks, continued at "
                       "%d: largest relative difference %.1e (limit %.0e)"
                       % (args.np, np_read, diff, args.limit))
    if args.np == 1:
        return fail_if(diff != 0.0, "coupled restart at 1 rank: the clump after %d + %d steps "
                       "equals the straight run bit for bit (largest relative difference %.1e)"
                       % (steps, steps, diff))
    stock_a, stock_b = continued("multisphere", "", "stock_")
    stock = np.abs(stock_b - b).max() / np.abs(a[:, 1:]).max()
    bad = fail_if(np.abs(stock_a - a).max() != 0.0 or stock != 0.0,
                  "coupled restart at %d ranks: stock fix multisphere gives the same clump as "
                  "multisphere/pgs, straight and continued, bit for bit (continued: largest "
                  "relative difference %.1e)" % (args.np, stock))
    return bad | fail_if(not diff <= args.roundoff, "coupled restart at %d ranks: the clump after "
                         "%d + %d steps equals the straight run to round-off (largest relative "
                         "difference %.1e, limit %.0e; stock fix multisphere: %.1e)"
                         % (args.np, steps, steps, diff, args.roundoff,
                            np.abs(stock_a - stock_b).max() / np.abs(a[:, 1:]).max()))


HARD = {"drop": {}, "d4": {"D": 0.040}, "cross": {"xbc": "p", "x0": -0.015, "vx": 0.8}}


def hard(args):
    settings = HARD[args.variant]
    work = os.path.join(args.work, "hard_%s" % args.variant)
    run(args, os.path.join(INPUTS, "in.couple.setup"), 1, dict(settings, pairstyle="gran"), work,
        copy=INPUTS)
    pgs = {"clumpfix": "multisphere/pgs", "steps": args.steps}
    paths = {}
    for np_ in sorted({1, args.np}):
        extra = {"px": 2} if (np_ == 2 and args.variant == "cross") else {}
        out = run(args, os.path.join(INPUTS, "in.couple"), np_, dict(pgs, tag="np%d" % np_,
                                                                     **extra), work)
        v, v0, q_in, q_out, rel = water_summary(out)
        paths[np_] = clump_snapshots(os.path.join(work, "clumps_np%d.txt" % np_))
        speed = max(np.linalg.norm(rows[:, 4:7], axis=1).max() for rows in paths[np_].values())
        x = np.array([rows[0, 1] for rows in paths[np_].values()])
        bad = fail_if(not speed <= args.vmax, "%s, %d rank(s): largest clump speed %.3f m/s (limit "
                      "%g)" % (args.variant, np_, speed, args.vmax))
        bad |= fail_if(not abs(rel) <= args.limit, "%s, %d rank(s): water balance error %.1e "
                       "(limit %.0e; %.2g m^3 splashed out)" % (args.variant, np_, rel,
                                                                args.limit, q_out))
        if args.variant == "cross":  # starts at x < 0, moves to +x, wraps at x = 0.1
            jumps = int(np.sum(np.abs(np.diff(x)) > 0.1))
            crossed = x[0] < 0 and np.any((x[:-1] < 0) & (x[1:] >= 0) & (np.diff(x) < 0.1))
            bad |= fail_if(jumps < 1 or not crossed, "%s, %d rank(s): the clump crossed x = 0 "
                           "(the rank border at 2 ranks) and the periodic border (%d time(s))"
                           % (args.variant, np_, jumps))
        if bad:
            return True
    if args.np == 1:
        return False
    a, b = paths[1], paths[args.np]
    steps = [s for s in sorted(a) if s in b]
    diff = max(np.abs(a[s][:, 1:] - b[s][:, 1:]).max() for s in steps)
    scale = max(np.abs(a[s][:, 1:]).max() for s in steps)
    return fail_if(not diff <= args.agree * scale, "%s: 1 and %d ranks agree along the whole path "
                   "to %.1e relative (limit %.0e, %d snapshots)"
                   % (args.variant, args.np, diff / scale, args.agree, len(steps)))


def channel(args):
    runner = os.path.join(ROOT, "cases", "channel", "run.sh")
    env = dict(os.environ, MOVBED=args.movbed, SETTLE="0.05", T="0.006", EVERY="40", POST="0",
               FLOW_VARS="-var dump_every 40 -var field_every 40")
    folders = {}
    for np_ in (1, 2):
        folder = os.path.join(args.work, "channel_np%d" % np_)
        os.makedirs(os.path.join(folder, "post"), exist_ok=True)
        if np_ == 2:  # the same bed
            for name in ("bed.restart", os.path.join("post", "settle_clumps.txt")):
                shutil.copy(os.path.join(folders[1], name), os.path.join(folder, name))
        proc = subprocess.run([runner, folder], env=dict(env, NP=str(np_),
                                                         SKIP_SETUP="1" if np_ == 2 else "0"),
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if proc.returncode != 0:
            return fail_if(True, "cases/channel/run.sh at %d rank(s) failed:\n%s"
                           % (np_, proc.stdout[-3000:]))
        folders[np_] = folder
    a, b = (last_snapshot(os.path.join(folders[n], "post", "clumps.txt")) for n in (1, 2))
    if a.shape != b.shape:
        return fail_if(True, "channel: %d clumps at 1 rank, %d at 2" % (len(a), len(b)))
    v_a, v_b = a[:, 6:9], b[:, 6:9]
    dv = np.abs(v_a - v_b).max() / max(np.abs(v_a).max(), 1e-30)
    fields = [sorted(glob.glob(os.path.join(folders[n], "post", "flow_*.h5")))[-1] for n in (1, 2)]
    with h5py.File(fields[0], "r") as fa, h5py.File(fields[1], "r") as fb:
        if fa.attrs["step"] != fb.attrs["step"]:
            return fail_if(True, "channel: the last fields are of steps %s and %s"
                           % (fa.attrs["step"], fb.attrs["step"]))
        u_a = np.stack([fa[c][...] for c in "uvw"])
        u_b = np.stack([fb[c][...] for c in "uvw"])
        step = int(np.asarray(fa.attrs["step"]).ravel()[0])
    du = np.abs(u_a - u_b).max() / np.abs(u_a).max()
    return fail_if(not (dv <= args.agree and du <= args.agree),
                   "channel, np1 against np2 after the first two coupling intervals (fluid step "
                   "%d, %d clumps): clump velocities differ by %.2e, the fluid velocity by %.2e "
                   "(relative to the largest; limit %g)" % (step, len(a), dv, du, args.agree))


def channel_physics(args):
    """The channel's physics checks (issue 12). --fixed: the flow over the bed held at rest
    (FIXED=1): its resistance, U/u* against Ferguson (2007) and the log law's kappa; with
    --worked T the bed is water-worked first (T s of the moving-bed run at the case's default
    cells, then settled again: FROM=). Otherwise the mobile bed: the water budget and, for the
    recirculating flume (equilibrium transport), the bedload against MPM / Wong & Parker; for
    the open flume the outflow and the clump accounting. The mobile bed's U/u* (and the open
    flume's bedload: a flume without a feed degrades, no equilibrium) are printed, not checked."""
    run_sh = os.path.join(ROOT, "cases", "channel", "run.sh")
    folder = os.path.join(args.work, "channel_%s%s" % (args.setup, "_fixed" if args.fixed else ""))
    env = dict(os.environ, MOVBED=args.movbed, NP=str(args.np), T=str(args.time),
               SETUP=args.setup, FIXED="1" if args.fixed else "0")
    if args.worked > 0:
        worked = os.path.join(args.work, "channel_%s_worked" % args.setup)
        proc = subprocess.run([run_sh, worked], env=dict(env, T=str(args.worked), FIXED="0"))
        if proc.returncode != 0:
            return fail_if(True, "cases/channel/run.sh (%s, %g s, the moving bed that works the "
                           "fixed bed) failed" % (args.setup, args.worked))
        env["FROM"] = worked
    if args.dx > 0:
        env["DX"] = "%g" % args.dx
    proc = subprocess.run([run_sh, folder], env=env)
    if proc.returncode != 0:
        return fail_if(True, "cases/channel/run.sh (%s, %g s) failed" % (args.setup, args.time))
    r = json.load(open(os.path.join(folder, "summary.json")))
    failed = False
    ratio = r["U_over_ustar"]
    resistance = ("U/u* = %.2f against Ferguson (2007) %.2f (within 20 %%; the rough log law "
                  "gives %.2f)" % (ratio, r["ferguson"], r["keulegan"]))
    kappa = r.get("kappa_fit")
    plain = r.get("kappa_fit_from_bed")
    fit = ("log law fitted to the velocity profile above the roughness (kappa, z0 and the "
           "zero-plane displacement d fitted): kappa = %s (0.41 within 20 %%)%s; the plain fit "
           "from the bed surface up gives %s"
           % ("%.3f" % kappa if kappa else "no fit",
              ", d = z_bed %+.1f mm" % ((r["kappa_fit_d_m"] - r["z_bed_m"]) * 1000)
              if kappa else "", "%.3f" % plain if plain else "no fit"))
    if args.fixed:
        failed |= fail_if(not abs(ratio / r["ferguson"] - 1) <= 0.2, "fixed bed: " + resistance)
        failed |= fail_if(not (kappa and abs(kappa / 0.41 - 1) <= 0.2), "fixed bed: " + fit)
        return failed
    print("INFO: mobile bed (not checked): %s; %s" % (resistance, fit))
    total = r["transport_total_kg_s_m"]
    best = min((abs(math.log(total / r[k])) if total > 0 and r[k] > 0 else float("inf"), k)
               for k in ("mpm_kg_s_m", "wong_parker_kg_s_m"))
    bedload = ("mixture bedload %.3g kg/s/m over t >= %.1f s: MPM %.3g, Wong & Parker %.3g, "
               "Wilcock & Crowe %.3g (within a factor of 2 of MPM or W&P)"
               % (total, r["from_s"], r["mpm_kg_s_m"], r["wong_parker_kg_s_m"],
                  sum(r["wilcock_crowe_kg_s_m"])))
    if args.setup == "recirculating":
        failed |= fail_if(not best[0] <= math.log(2), bedload)
    else:  # the open flume without a feed is not at equilibrium: its bed degrades
        print("INFO: open flume, no feed (not checked): " + bedload)
    if args.setup == "open":
        q_in, q_out = r.get("inflow_m3_s", 0), r.get("outflow_m3_s", 0)
        failed |= fail_if(not (q_in > 0 and abs(q_out / q_in - 1) <= 0.01),
                          "outflow %.5g m^3/s against inflow %.5g m^3/s (within 1 %%)"
                          % (q_out, q_in))
        failed |= fail_if(not r["accounted"], "clumps: %d at the start + %d fed - %d left = %d "
                          "now" % (r["clumps_first"], r["clumps_fed"], r["clumps_left"],
                                   r["clumps"]))
    else:
        text = open(os.path.join(folder, "log.flow")).read()
        pattern = r"balance error [0-9.e+-]+ m\^3 \(relative ([0-9.e+-]+)\)"
        rel = float(re.findall(pattern, text)[-1])
        failed |= fail_if(not abs(rel) <= 1e-10, "water volume kept to %.1e relative (1e-10)"
                          % rel)
    return failed


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=["archimedes", "bed", "rod_floor", "settling", "shear",
                                     "momentum", "restart", "hard", "channel", "channel_physics"])
    ap.add_argument("--movbed", required=True)
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--np-read", type=int, default=0)
    ap.add_argument("--work", default=".")
    ap.add_argument("--kind", default="sphere")
    ap.add_argument("--case-name", default="E4")
    ap.add_argument("--n", type=float, default=8)
    ap.add_argument("--time", type=float, default=0)
    ap.add_argument("--limit", type=float, default=0.01)
    ap.add_argument("--roundoff", type=float, default=1e-12)
    ap.add_argument("--umax", type=float, default=1e-6)
    ap.add_argument("--buoyancy", type=float, default=0,
                    help="bed: largest relative error of the fluid force against rho_w g V")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--variant", choices=sorted(HARD), default="drop")
    ap.add_argument("--vmax", type=float, default=3.0)
    ap.add_argument("--agree", type=float, default=1e-6)
    ap.add_argument("--setup", choices=["recirculating", "open"], default="recirculating")
    ap.add_argument("--zrange", default="", help="bed: 'z_lo z_hi' of the watching fluid")
    ap.add_argument("--fixed", action="store_true", help="channel_physics: the bed held at rest")
    ap.add_argument("--worked", type=float, default=0,
                    help="channel_physics --fixed: s of moving-bed flow that work the bed first")
    ap.add_argument("--dx", type=float, default=0, help="channel_physics: fluid cells (m)")
    args = ap.parse_args()
    args.work = os.path.abspath(args.work)
    cases = {"archimedes": archimedes, "bed": bed, "rod_floor": rod_floor, "settling": settling,
             "shear": shear,
             "momentum": momentum, "restart": restart, "hard": hard, "channel": channel,
             "channel_physics": channel_physics}
    sys.exit(1 if cases[args.case](args) else 0)


if __name__ == "__main__":
    main()
