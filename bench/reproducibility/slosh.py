#!/usr/bin/env python3
"""np1 against np2 in a sloshing tank, beside np1 against a round-off perturbation of itself.

Issue 11, item 7: a closed tank sloshing (cases/dam_break/in.dam_break with top wall, 32 x 32
cells) agrees at np1 and np2 to the pressure tolerance for a while, then the two runs part.
Whether that is a defect of the decomposition or round-off amplified by the flow is told by a
third run: np1 again with gravity changed by one part in 1e14 (-9.8100000000001 m/s^2). If the
np2 run parts from np1 no earlier and no faster than the perturbed run does, the rank count is
one more round-off-sized perturbation of a flow that amplifies any (the plunging breaker after
the surge hits the far wall, at about t = 0.5 s, and its splash).

Runs the three cases, compares the fields at every output (tools/compare_runs.py: largest
velocity difference relative to the largest speed, largest volume-fraction difference), and
  --check: asserts (a CTest) that np1 and np2 agree to 1e-9 before t = 0.45 s, and that the
           times at which the np2 and the perturbed differences first pass 1e-6 and 1e-3 lie
           within 0.15 s of each other (T >= 1.6 s: the difference passes 1e-3 near 1.4 s);
  --report FILE: writes a Markdown table and FILE's .png plot (bench/reproducibility/run.sh).
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
INTERVAL = 0.005  # s, the output interval of in.dam_break (output 1, timestep 0.005)


def run(movbed, mpiexec, np_, folder, extra):
    os.makedirs(folder, exist_ok=True)
    cmd = [mpiexec, "-np", str(np_), movbed, "-in",
           os.path.join(ROOT, "cases", "dam_break", "in.dam_break"), "-echo", "none",
           "-log", "log.liggghts", "-var", "top", "wall"] + extra
    proc = subprocess.run(cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace")
    if proc.returncode != 0:
        sys.exit("slosh.py: %s failed (exit %d):\n%s" % (" ".join(cmd), proc.returncode,
                                                       proc.stdout[-3000:]))


def compare(a, b):
    out = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "compare_runs.py"), a, b,
                          "--prefix", "dam"], stdout=subprocess.PIPE, text=True, check=True)
    rows = []
    for line in out.stdout.split("\n"):
        if line.strip():
            step, du, df = line.split()
            rows.append((int(step) * INTERVAL, float(du), float(df)))
    return rows


def first_time(rows, level):
    for t, du, _ in rows:
        if du > level:
            return t
    return None


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--movbed", default=os.path.join(ROOT, "build", "bin", "movbed"))
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--work", default="slosh")
    p.add_argument("--N", type=int, default=32)
    p.add_argument("--T", type=float, default=2.0)
    p.add_argument("--check", action="store_true")
    p.add_argument("--report")
    args = p.parse_args()
    common = ["-var", "N", str(args.N), "-var", "T", str(args.T)]
    folders = {k: os.path.join(args.work, k) for k in ("np1", "np2", "np1_perturbed")}
    run(args.movbed, args.mpiexec, 1, folders["np1"], common)
    run(args.movbed, args.mpiexec, 2, folders["np2"], common)
    run(args.movbed, args.mpiexec, 1, folders["np1_perturbed"], common + ["-var", "g",
                                                                          "-9.8100000000001"])
    ranks = compare(folders["np1"], folders["np2"])
    perturbed = compare(folders["np1"], folders["np1_perturbed"])
    levels = (1e-9, 1e-6, 1e-3, 1e-2)
    print("relative velocity difference from np1 passes, at t (s):")
    print("%-10s %12s %12s" % ("level", "np2", "g + 1e-14"))
    for level in levels:
        print("%-10g %12s %12s" % (level, first_time(ranks, level), first_time(perturbed, level)))
    if args.report:
        write_report(args, ranks, perturbed, levels)
    if args.check:
        problems = []
        early = [du for t, du, _ in ranks if t < 0.45]
        if max(early) > 1e-9:
            problems.append("np1 and np2 differ by %.2e before t = 0.45 s (limit 1e-9)"
                            % max(early))
        for level in (1e-6, 1e-3):
            a, b = first_time(ranks, level), first_time(perturbed, level)
            if a is None or b is None or abs(a - b) > 0.15:
                problems.append("at level %g: np2 parts at t = %s s, the 1e-14 perturbation at "
                                "t = %s s (must agree within 0.15 s)" % (level, a, b))
        if problems:
            sys.exit("FAIL: " + "; ".join(problems))
        print("PASS: np2 parts from np1 as a 1e-14 perturbation of gravity does")


def write_report(args, ranks, perturbed, levels):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    png = os.path.splitext(args.report)[0] + ".png"
    fig, ax = plt.subplots(figsize=(7, 4))
    for rows, label in ((ranks, "np2 against np1"), (perturbed, "np1, g + 1e-14 relative, against np1")):
        ax.semilogy([r[0] for r in rows[1:]], [max(r[1], 1e-17) for r in rows[1:]], label=label)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("max |u difference| / max |u|")
    ax.set_title("closed dam-break tank, %d x %d cells" % (args.N, args.N))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    with open(args.report, "w") as out:
        out.write("# Reproducibility across rank counts\n\n")
        out.write("Written by `bench/reproducibility/run.sh` (bench/reproducibility/slosh.py). "
                  "A closed tank sloshing (cases/dam_break/in.dam_break, top wall, %d x %d cells, "
                  "%g s): np2 against np1, beside np1 against np1 with gravity changed by one "
                  "part in 10^14. Largest velocity difference relative to the largest speed, "
                  "and largest volume-fraction difference, at the outputs.\n\n"
                  % (args.N, args.N, args.T))
        out.write("![difference against time](%s)\n\n" % os.path.basename(png))
        out.write("| level | np2 parts at t (s) | g + 1e-14 parts at t (s) |\n|---|---|---|\n")
        for level in levels:
            out.write("| %g | %s | %s |\n" % (level, first_time(ranks, level),
                                             first_time(perturbed, level)))
        out.write("\n| t (s) | np2: du | np2: df | g + 1e-14: du | g + 1e-14: df |\n"
                  "|---|---|---|---|---|\n")
        for (t, du, df), (_, pu, pf) in zip(ranks[::20], perturbed[::20]):
            out.write("| %.2f | %.1e | %.1e | %.1e | %.1e |\n" % (t, du, df, pu, pf))
        out.write("\nBoth differences start at the pressure tolerance (1e-10 relative residual) "
                  "and stay there while the surge runs along the floor; both grow by orders of "
                  "magnitude when it hits the far wall and plunges (t of about 0.5 s) and reach "
                  "O(1) in the splash that follows. The rank count acts as one more round-off "
                  "perturbation of a flow that amplifies every perturbation: expect np1 = np2 to "
                  "the pressure tolerance before breaking, and the same statistics, not the same "
                  "instantaneous fields, after it.\n")
    print("wrote %s and %s" % (args.report, png))


if __name__ == "__main__":
    main()
