#!/usr/bin/python3
"""Fluid verification and regression through movbed input scripts, as a user runs them.

  cavity      lid-driven cavity (cases/cavity) at --re for --cells N1 N2 ...: centre-line u
              against Ghia, Ghia & Shin (1982) (tests/reference/ghia1982_centerline_u.csv):
              max error at the finest grid <= --limit, the error against Ghia falls from the
              coarsest to the next grid, and the solution converges: the grid-to-grid change of
              u falls at every refinement, at an observed order >= --order on the finest
              three. (Below a few 1e-3 the error against Ghia stops falling: their own
              129-point solution is no closer; the Richardson extrapolation of the two finest
              grids is printed against the table.)
  dam_break   Martin & Moyce (1952) dam break (cases/dam_break) at --cells N for each --vof
              scheme: mean front deviation (T offset 0.175, the usual gate-removal time) <=
              --limit for every scheme, reported side by side; water volume conserved to
              --volume relative (closed tank, open top never reached).
  balance     cases/dam_break at --cells N for --time T long enough that the run-up reaches the
              open top (issue 11: water came back in through it): what enters through the
              atmosphere face is air (inflow exactly 0), the water volume never exceeds the
              initial one, and volume - (initial + inflow - outflow) stays within --limit of
              the initial volume (round-off), for each --vof scheme at --np ranks.
  decompose   tests/regression/inputs/in.fluid_box3d on processor grids --grids "1 1 1" ...:
              every field equal to the first grid's within --limit (pressure tolerance 1e-12 in all
              stages), velocities relative to the largest speed, p to the largest |p|.
  reference   cases/dam_break at --cells N (THINC and donor-cell, CFL 0.5, each of --projections)
              against the stored front history
              tests/regression/reference/dam_break_n<N>_<vof>_p<projections>.csv: every Z within
              --limit; --regenerate rewrites the files (the command is stored in them).
  restart     the same box run for 2T straight and as T + restart + T (the second half at
              --np-read ranks): fields identical bit for bit at the same rank count, within
              --limit (solver tolerance) at another.
  damaged_restart  a restart file of the same box with one water fraction set to 7 (a damaged or
              foreign file): reading it stops with a clear error, naming the file; and output
              files are written under a temporary name and renamed (no .part file is left).
  initial_flow  keyword 'initial_flow log u* z0 z_bed' in a periodic box of water under air: the
              velocity of the set-up fields equals (u*/0.41) ln(1 + (z - z_bed)/z0) along x in
              the water cells above z_bed to --limit relative, zero below z_bed and in the air,
              and v = w = 0 (the set-up projection keeps a profile that varies along z only).
Each prints its numbers; a failed check exits non-zero with the reason.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import cavity_centerlines  # noqa: E402
import dam_break_front  # noqa: E402

FIELDS = ("u", "v", "w", "p", "f")


def run(args, script, np_, variables, cwd, copy=None):
    """Runs `script` with movbed at np_ ranks in cwd (after copying the files of folder `copy`
    there); returns the screen output, or exits with the failure."""
    os.makedirs(cwd, exist_ok=True)
    if copy:
        for name in os.listdir(copy):
            shutil.copy(os.path.join(copy, name), cwd)
    cmd = [args.mpiexec, "-np", str(np_)] if np_ > 1 else []
    if np_ > 1 and os.cpu_count() and np_ > os.cpu_count():
        cmd.append("--oversubscribe")
    cmd += [args.movbed, "-in", script, "-echo", "none", "-log", "log.movbed"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace")
    if r.returncode != 0:
        sys.stdout.write(r.stdout[-3000:] + r.stderr[-3000:])
        raise SystemExit("FAIL: %s exited with %d" % (" ".join(cmd), r.returncode))
    return r.stdout


def last_fields(prefix):
    files = sorted(glob.glob(prefix + "_*.h5"))
    if not files:
        raise SystemExit("FAIL: no field files %s_*.h5" % prefix)
    with h5py.File(files[-1], "r") as f:
        return {k: f[k][:] for k in FIELDS}, float(f.attrs["time"])


def fail_if(condition, message):
    print(("FAIL: " if condition else "ok: ") + message)
    return condition


def cavity(args):
    yr, ur = cavity_centerlines.reference(args.re)
    profiles, errors = [], []
    for n in args.cells:
        work = os.path.join(args.work, "cavity_re%g_n%d" % (args.re, n))
        run(args, os.path.join(ROOT, "cases", "cavity", "in.cavity"), args.np,
            {"Re": args.re, "N": n, "T": args.time, "out": "cavity"}, work)
        files = sorted(glob.glob(os.path.join(work, "cavity_*.h5")))
        yu, uu, _, _ = cavity_centerlines.centre_lines(files[-1])
        profiles.append(np.interp(yr, yu, uu))
        errors.append(np.abs(profiles[-1] - ur).max())
        print("cavity Re %g N %d: max |u - u_Ghia| = %.4f U_lid" % (args.re, n, errors[-1]))
    changes = [np.abs(profiles[i + 1] - profiles[i]).max() for i in range(len(profiles) - 1)]
    orders = [np.log2(changes[i] / changes[i + 1]) for i in range(len(changes) - 1)]
    print("cavity Re %g: grid-to-grid max change of u %s, observed orders %s"
          % (args.re, " ".join("%.4f" % c for c in changes), " ".join("%.2f" % o for o in orders)))
    if len(profiles) > 1:
        extrapolated = profiles[-1] + (profiles[-1] - profiles[-2]) / 3.0
        print("cavity Re %g: Richardson extrapolation minus Ghia: %s"
              % (args.re, " ".join("%+.4f" % d for d in extrapolated - ur)))
    bad = fail_if(errors[-1] > args.limit, "error at N = %d is %.4f (limit %.3f)"
                  % (args.cells[-1], errors[-1], args.limit))
    bad |= fail_if(len(errors) > 1 and errors[1] >= errors[0],
                   "error falls from N = %d to %d" % tuple(args.cells[:2]))
    bad |= fail_if(any(o <= 0 for o in orders), "the grid-to-grid change falls at every refinement")
    bad |= fail_if(bool(orders) and orders[-1] < args.order,
                   "observed order of the finest three grids >= %.1f" % args.order)
    return bad


def water_summary(log):
    """The last water summary line of fix movbed/fluid: volume, initial, inflow, outflow and
    the relative balance error."""
    m = re.findall(r"water volume (\S+) m\^3, at setup (\S+) m\^3, inflow (\S+) m\^3, outflow "
                   r"(\S+) m\^3, balance error \S+ m\^3 \(relative (\S+)\)", log)
    if not m:
        raise SystemExit("FAIL: no water summary line in the output")
    return [float(x) for x in m[-1]]


def volume_change(log):
    v, v0, _, _, _ = water_summary(log)
    return abs(v - v0) / v0


def balance(args):
    bad = False
    for vof in args.vof:
        work = os.path.join(args.work, "balance_%s_n%d" % (vof, args.cells[0]))
        out = run(args, os.path.join(ROOT, "cases", "dam_break", "in.dam_break"), args.np,
                  {"N": args.cells[0], "vof": vof, "T": args.time, "out": "dam"}, work)
        v, v0, q_in, q_out, rel = water_summary(out)
        print("%s, %d ranks, %g s: water %.9g m^3 of %.9g, inflow %.3g, outflow %.3g m^3, "
              "balance error %.2e" % (vof, args.np, args.time, v, v0, q_in, q_out, rel))
        bad |= fail_if(q_in != 0.0, "%s: no water enters through the atmosphere face (%.3g m^3)"
                       % (vof, q_in))
        bad |= fail_if(not v <= v0 * (1 + args.limit), "%s: the water volume does not grow "
                       "(%.3e relative)" % (vof, (v - v0) / v0))
        bad |= fail_if(not abs(rel) <= args.limit, "%s: water balance error %.2e (limit %.0e)"
                       % (vof, rel, args.limit))
    return bad


def dam_break(args):
    bad = False
    rows = []
    for i, vof in enumerate(args.vof):
        work = os.path.join(args.work, "dam_break_%s_n%d" % (vof, args.cells[0]))
        for old in glob.glob(os.path.join(work, "dam_*.h5")):
            os.remove(old)
        out = run(args, os.path.join(ROOT, "cases", "dam_break", "in.dam_break"), args.np,
                  {"N": args.cells[0], "vof": vof, "T": args.time, "out": "dam", "cfl": args.cfl,
                   "tol": 1e-8}, work)
        T, Z = dam_break_front.front_history(os.path.join(work, "dam"), 0.1461, 9.81)
        d, n = dam_break_front.deviation(T, Z, 0.175)
        d0, _ = dam_break_front.deviation(T, Z, 0.0)
        dv = volume_change(out)
        rows.append((vof, d, d0, n, dv))
        bad |= fail_if(d > args.limit, "%s: mean front deviation %.2f %% (limit %.1f %%)"
                       % (vof, 100 * d, 100 * args.limit))
        bad |= fail_if(not dv <= args.volume, "%s: water volume change %.2e (limit %.0e)"
                       % (vof, dv, args.volume))
    print("dam break N = %d: scheme, deviation (T + 0.175), deviation (no offset), points, "
          "volume change" % args.cells[0])
    for vof, d, d0, n, dv in rows:
        print("  %-6s %6.2f %% %6.2f %% %3d %9.2e" % (vof, 100 * d, 100 * d0, n, dv))
    return bad


def reference(args):
    bad = False
    n = args.cells[0]
    for projections in args.projections:
        for vof in args.vof:
            bad |= reference_run(args, n, vof, projections)
    return bad


def reference_run(args, n, vof, projections):
    work = os.path.join(args.work, "reference_%s_n%d_p%d" % (vof, n, projections))
    for old in glob.glob(os.path.join(work, "dam_*.h5")):
        os.remove(old)
    run(args, os.path.join(ROOT, "cases", "dam_break", "in.dam_break"), args.np,
        {"N": n, "vof": vof, "T": args.time, "out": "dam", "cfl": 0.5, "tol": 1e-10,
         "projections": projections}, work)
    T, Z = dam_break_front.front_history(os.path.join(work, "dam"), 0.1461, 9.81)
    path = os.path.join(HERE, "reference", "dam_break_n%d_%s_p%d.csv" % (n, vof, projections))
    if args.regenerate:
        with open(path, "w") as f:
            f.write("# front Z(T) of cases/dam_break, N = %d, vof %s, projections %d, cfl 0.5, "
                    "tolerance 1e-10, %g s, 1 rank; regenerate with:\n# tests/regression/"
                    "fluid_cases.py reference --movbed build/bin/movbed --cells %d "
                    "--time %g --projections %d --regenerate\nT,Z\n"
                    % (n, vof, projections, args.time, n, args.time, projections))
            for t, z in zip(T, Z):
                f.write("%.9f,%.12f\n" % (t, z))
        print("wrote %s" % path)
        return False
    rows = [l for l in open(path) if not l.startswith("#")]
    ref = np.genfromtxt(rows, delimiter=",", names=True)
    if len(ref["T"]) != len(T) or np.abs(ref["T"] - T).max() > 1e-9:
        return fail_if(True, "%s: output times differ from %s" % (vof, path))
    diff = np.abs(ref["Z"] - Z).max()
    return fail_if(diff > args.limit, "%s, projections %d: front history equals the stored "
                   "reference within %.0e (largest difference %.2e, %d ranks)"
                   % (vof, projections, args.limit, diff, args.np))


def decompose(args):
    script = os.path.join(HERE, "inputs", "in.fluid_box3d")
    results = []
    for grid in args.grids:
        px, py, pz = (int(x) for x in grid.split())
        work = os.path.join(args.work, "box3d_%d%d%d" % (px, py, pz))
        run(args, script, px * py * pz, {"px": px, "py": py, "pz": pz, "T": args.time,
                                         "extra": "output 10 box"}, work)
        results.append((grid, last_fields(os.path.join(work, "box"))[0]))
    bad = False
    ref_grid, ref = results[0]
    speed = max(np.abs(ref[k]).max() for k in ("u", "v", "w"))
    scale = {"u": speed, "v": speed, "w": speed, "p": np.abs(ref["p"]).max(), "f": 1.0}
    for grid, fields in results[1:]:
        diff = max(np.abs(fields[k] - ref[k]).max() / scale[k] for k in FIELDS)
        bad |= fail_if(diff > args.limit, "grid %s vs %s: largest relative field difference "
                       "%.2e (limit %.0e)" % (grid, ref_grid, diff, args.limit))
    return bad


def restart(args):
    script = os.path.join(HERE, "inputs", "in.fluid_box3d")
    steps = int(round(args.time / 0.005))
    straight = os.path.join(args.work, "restart_straight")
    split = os.path.join(args.work, "restart_split")
    grid = {"px": args.np}
    run(args, script, args.np, dict(grid, T=2 * args.time, extra="output %d box" % (2 * steps)),
        straight)
    run(args, script, args.np, dict(grid, T=args.time, extra="restart %d rs" % steps), split)
    rfile = "rs_%010d.h5" % steps
    np_read = args.np_read or args.np
    run(args, script, np_read, {"px": np_read, "T": args.time,
                                "extra": "read_restart %s output %d box" % (rfile, steps)}, split)
    a, ta = last_fields(os.path.join(straight, "box"))
    b, tb = last_fields(os.path.join(split, "box"))
    diff = max(np.abs(a[k] - b[k]).max() / max(np.abs(a[k]).max(), 1e-30) for k in FIELDS)
    bad = fail_if(abs(ta - tb) > 1e-12, "time after restart %.9g vs straight %.9g" % (tb, ta))
    if np_read == args.np:
        bad |= fail_if(diff != 0.0, "restarted run equals the straight run bit for bit (largest "
                       "relative difference %.2e)" % diff)
    else:
        bad |= fail_if(diff > args.limit, "restart written at %d ranks, continued at %d: largest "
                       "relative difference %.2e (limit %.0e)"
                       % (args.np, np_read, diff, args.limit))
    return bad


def damaged_restart(args):
    script = os.path.join(HERE, "inputs", "in.fluid_box3d")
    steps = int(round(args.time / 0.005))
    work = os.path.join(args.work, "damaged_restart")
    run(args, script, args.np, {"px": args.np, "T": args.time,
                                "extra": "restart %d rs output %d box" % (steps, steps)}, work)
    bad = fail_if(bool(glob.glob(os.path.join(work, "*.part"))),
                  "no temporary (.part) output file is left after the run")
    rfile = os.path.join(work, "rs_%010d.h5" % steps)
    with h5py.File(rfile, "r+") as f:
        f["f"][0, 0, 0] = 7.0
    cmd = [args.mpiexec, "-np", str(args.np)] if args.np > 1 else []
    cmd += [args.movbed, "-in", script, "-echo", "none", "-log", "none", "-var", "px", str(args.np),
            "-var", "T", str(args.time), "-var", "extra", "read_restart %s" % rfile]
    r = subprocess.run(cmd, cwd=work, capture_output=True, text=True, errors="replace")
    out = r.stdout + r.stderr
    expected = "restart file '%s' holds water fractions outside [0, 1] (up to 7" % rfile
    bad |= fail_if(r.returncode == 0 or expected not in out,
                   "reading the damaged restart file stops (exit %d) with: %s"
                   % (r.returncode, expected))
    return bad


INITIAL_FLOW = """units si
atom_style sphere
atom_modify map array sort 0 0
boundary p p f
region b block 0 0.2 0 0.1 0 0.2 units box
create_box 1 b
region w block INF INF INF INF INF 0.15 units box
fix f all movbed/fluid dx 0.01 water w boundary zhi atmosphere initial_flow log 0.05 0.002 0.04 output 1 flow
timestep 1e-6
run 1
"""


def initial_flow(args):
    work = os.path.join(args.work, "initial_flow_np%d" % args.np)
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "in.initial_flow"), "w") as f:
        f.write(INITIAL_FLOW)
    run(args, "in.initial_flow", args.np, {}, work)
    with h5py.File(os.path.join(work, "flow_0000000000.h5"), "r") as f:
        u, v, w, frac = (f[k][:] for k in ("u", "v", "w", "f"))
    z = (np.arange(u.shape[0]) + 0.5) * 0.01
    expected = np.where(z > 0.04, 0.05 / 0.41 * np.log1p(np.maximum(z - 0.04, 0) / 0.002), 0.0)
    water = frac.min(axis=(1, 2)) > 1 - 1e-12
    air = frac.max(axis=(1, 2)) < 1e-12
    err = np.abs(u[water] - expected[water][:, None, None]).max() / expected.max()
    bad = fail_if(not err <= args.limit, "initial_flow: u in the water equals the log law to %.1e "
                  "relative (limit %.0e; %d water layers, largest %.4f m/s)"
                  % (err, args.limit, int(water.sum()), expected[water].max()))
    bad |= fail_if(np.abs(u[air]).max() != 0.0 or np.abs(u[z < 0.04]).max() != 0.0,
                   "initial_flow: air and the layers below z_bed at rest (largest %.1e m/s)"
                   % max(np.abs(u[air]).max(), np.abs(u[z < 0.04]).max()))
    return bad | fail_if(max(np.abs(v).max(), np.abs(w).max()) > args.limit * expected.max(),
                         "initial_flow: v = w = 0 (largest %.1e m/s)"
                         % max(np.abs(v).max(), np.abs(w).max()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=["cavity", "dam_break", "balance", "reference", "decompose",
                                     "restart", "damaged_restart", "initial_flow"])
    ap.add_argument("--regenerate", action="store_true", help="reference: rewrite the files")
    ap.add_argument("--movbed", required=True)
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--np-read", type=int, default=0, help="restart: ranks of the continued run")
    ap.add_argument("--work", default=".")
    ap.add_argument("--re", type=float, default=100)
    ap.add_argument("--cells", type=int, nargs="+", default=[32])
    ap.add_argument("--time", type=float, default=1.0)
    ap.add_argument("--limit", type=float, default=0.02)
    ap.add_argument("--order", type=float, default=1.5)
    ap.add_argument("--volume", type=float, default=1e-10)
    ap.add_argument("--cfl", type=float, default=0.5)
    ap.add_argument("--vof", nargs="+", default=["thinc", "donor"])
    ap.add_argument("--projections", type=int, nargs="+", default=[1],
                    help="reference: pressure solves per step of each run (1, 3)")
    ap.add_argument("--grids", nargs="+", default=["1 1 1", "2 1 1", "1 2 1"])
    args = ap.parse_args()
    args.work = os.path.abspath(args.work)
    cases = {"cavity": cavity, "dam_break": dam_break, "balance": balance, "reference": reference,
             "decompose": decompose, "restart": restart, "damaged_restart": damaged_restart,
             "initial_flow": initial_flow}
    bad = cases[args.case](args)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
