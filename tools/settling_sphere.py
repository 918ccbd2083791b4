#!/usr/bin/python3
"""ten Cate et al. (2002) settling sphere: the sphere's history from cases/settling_sphere into
CSV files and a plot against the measured peak velocity.

  settling_sphere.py HISTORY --case E1|E4|custom [--rho-f R --mu-f M] --out DIR [--label L]
      HISTORY: the file `t z vz` written by in.settling_sphere (fix print). Writes
      DIR/velocity.csv (t,u_z: time and the sphere's vertical velocity, positive downwards),
      DIR/position.csv (t,z: centre height above the floor), DIR/settling.png, and prints the
      peak velocity and, for E1 and E4, its error against ten Cate's measured u_max
      (tests/reference/tencate2002_settling.csv).
  settling_sphere.py --terminal RHO_F MU_F
      prints the unbounded terminal velocity of the sphere from Abraham's (1970) drag law,
      C_d = 24/9.06^2 (9.06/sqrt(Re) + 1)^2, (rho_p - rho_f) g pi d^3/6 = C_d rho_f u^2 pi d^2/8.
"""
import argparse
import csv
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
REFERENCE = os.path.join(HERE, "..", "tests", "reference", "tencate2002_settling.csv")
D, RHO_P, G = 0.015, 1120.0, 9.81


def reference():
    """{case: row} from the reference table (floats)."""
    with open(REFERENCE) as f:
        rows = csv.DictReader(l for l in f if not l.startswith("#"))
        return {r["case"]: {k: float(v) for k, v in r.items() if k != "case"} for r in rows}


def terminal_velocity(rho_f, mu_f, d=D, rho_p=RHO_P, g=G):
    """Unbounded terminal velocity (m/s) by Abraham's drag law, solved by bisection."""
    def excess(u):
        re = rho_f * u * d / mu_f
        cd = 24.0 / 9.06 ** 2 * (9.06 / math.sqrt(re) + 1.0) ** 2
        return (rho_p - rho_f) * g * math.pi * d ** 3 / 6 - cd * rho_f * u * u * math.pi * d * d / 8
    lo, hi = 1e-9, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if excess(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def read_history(path):
    t, z, w = [], [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3 or line.startswith("#") or parts[0] == "t":
                continue
            t.append(float(parts[0])), z.append(float(parts[1])), w.append(-float(parts[2]))
    return t, z, w


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("history", nargs="?")
    ap.add_argument("--case", default="custom")
    ap.add_argument("--rho-f", type=float)
    ap.add_argument("--mu-f", type=float)
    ap.add_argument("--out", default=".")
    ap.add_argument("--label", default="movbed")
    ap.add_argument("--terminal", nargs=2, type=float, metavar=("RHO_F", "MU_F"))
    args = ap.parse_args()
    if args.terminal:
        print("%.5f" % terminal_velocity(*args.terminal))
        return
    ref = reference().get(args.case)
    rho_f = args.rho_f if args.rho_f else ref["rho_f"]
    mu_f = args.mu_f if args.mu_f else ref["mu_f"]
    t, z, w = read_history(args.history)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "velocity.csv"), "w") as f:
        f.write("t,u_z\n" + "".join("%.6f,%.8g\n" % p for p in zip(t, w)))
    with open(os.path.join(args.out, "position.csv"), "w") as f:
        f.write("t,z\n" + "".join("%.6f,%.8g\n" % p for p in zip(t, z)))
    k = max(range(len(w)), key=lambda i: w[i])
    u_inf = terminal_velocity(rho_f, mu_f)
    line = "peak u_z %.5f m/s at t = %.3f s (u_inf %.5f m/s by Abraham's law)" % (w[k], t[k], u_inf)
    if ref:
        line += "; measured u_max %.4f m/s, error %+.2f %%" % (
            ref["u_max"], 100 * (w[k] / ref["u_max"] - 1))
    print(line)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(t, w, label=args.label)
    if ref:
        ax[0].axhline(ref["u_max"], color="k", ls="--", label="measured u_max (ten Cate 2002)")
    ax[0].axhline(u_inf, color="grey", ls=":", label="u_inf (Abraham, unbounded)")
    ax[0].set_xlabel("t (s)"), ax[0].set_ylabel("settling velocity (m/s)")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, z)
    ax[1].set_xlabel("t (s)"), ax[1].set_ylabel("centre height above the floor (m)")
    fig.suptitle("settling sphere %s: rho_f %g kg/m^3, mu_f %g Pa s" % (args.case, rho_f, mu_f))
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "settling.png"), dpi=120)


if __name__ == "__main__":
    main()
