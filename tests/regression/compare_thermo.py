#!/usr/bin/env python3
"""Run one LIGGGHTS input script with /usr/bin/liggghts and with movbed and require identical
thermo output.

Oracle: stock LIGGGHTS itself. movbed creates the same LIGGGHTS instance from the same library
and only adds styles, so every thermo line (step, atoms, energies, fix outputs) must match
character for character at the same rank count.

The script is copied with its folder into a scratch directory per executable. To keep CI short,
every `run N` (and the integer `variable X equal N` that a `run ${X}` uses) is scaled by
--scale, `thermo N` is set to --thermo, dumps are removed, and for np > 1 a `processors 1 1 1`
line is dropped.

With --pgs the movbed run uses the script switched to movbed's clump contacts as a user would
switch it: `fix ... multisphere` becomes `multisphere/pgs history liggghts mass_properties
template` (stock's history rule and mass properties, so the trajectories stay bit-identical),
`pair_style gran ...` becomes `pair_style none` (no pair_coeff), and `fix check/timestep/gran`
becomes `fix check/timestep/pgs` (same arguments and outputs). --pgs-options adds keywords to
that fix (for example `threads 2`, or `sort 0`: without it the fix reorders the atoms every
1000 steps, so that thermo's sums over atoms, such as ke, may differ in the last digit).

Usage: compare_thermo.py --liggghts EXE --movbed EXE --mpiexec EXE --np N
                         --tutorial DIR --script in.x [--scale S] [--thermo K] [--workdir D]
                         [--pgs [--pgs-options "KEYWORDS"]]
"""
import argparse
import difflib
import os
import re
import shutil
import subprocess
import sys


def shorten(text, scale, thermo, np):
    """Returns the input script rewritten as described in the module docstring."""
    run_vars = set(re.findall(r"^\s*run\s+\$\{(\w+)\}", text, flags=re.M))

    def scaled(n):
        n = int(n)
        return str(n if n <= 1 else max(1, round(n * scale)))

    out = []
    for line in text.splitlines():
        code = line.split("#", 1)[0]
        words = code.split()
        if not words:
            out.append(line)
            continue
        cmd = words[0]
        if cmd in ("dump", "undump", "dump_modify"):
            continue
        if cmd == "processors" and np > 1:
            continue
        if cmd == "run" and len(words) > 1 and re.fullmatch(r"\d+", words[1]):
            words[1] = scaled(words[1])
            line = " ".join(words)
        elif cmd == "variable" and len(words) == 4 and words[1] in run_vars \
                and words[2] == "equal" and re.fullmatch(r"\d+", words[3]):
            words[3] = scaled(words[3])
            line = " ".join(words)
        elif cmd == "thermo" and thermo is not None and len(words) == 2:
            line = "thermo %d" % thermo
        out.append(line)
    return "\n".join(out) + "\n"


def to_pgs(text, options=""):
    """The script switched to fix multisphere/pgs (see the module docstring)."""
    out = []
    for line in text.splitlines():
        words = line.split("#", 1)[0].split()
        if words[:1] == ["pair_coeff"]:
            continue
        if words[:1] == ["pair_style"]:
            line = "pair_style none"
        elif words[:1] == ["fix"] and len(words) >= 4 and words[3] == "multisphere":
            line = " ".join(words[:3] + ["multisphere/pgs", "history", "liggghts",
                                         "mass_properties", "template"] + words[4:]
                            + options.split())
        elif words[:1] == ["fix"] and len(words) >= 4 and words[3] == "check/timestep/gran":
            line = " ".join(words[:3] + ["check/timestep/pgs"] + words[4:])
        out.append(line)
    return "\n".join(out) + "\n"


def thermo_lines(screen):
    """The thermo blocks: the header line starting with 'Step' and the data rows after it."""
    rows, inside = [], False
    for line in screen.splitlines():
        words = line.split()
        if words and words[0] == "Step":
            inside = True
            rows.append(line.strip())
            continue
        if inside and line.startswith("Loop time"):
            inside = False
            continue
        if inside and words and re.fullmatch(r"-?\d+", words[0]):
            rows.append(" ".join(words))
    return rows


def run_case(exe, args, workdir, script_text, script_name):
    if os.path.exists(workdir):
        shutil.rmtree(workdir)
    shutil.copytree(args.tutorial, workdir)
    os.makedirs(os.path.join(workdir, "post"), exist_ok=True)
    with open(os.path.join(workdir, script_name), "w") as f:
        f.write(script_text)
    cmd = [args.mpiexec, "-np", str(args.np)] + args.mpiexec_flags + \
          [exe, "-in", script_name, "-log", "log.run"]
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, errors="replace", timeout=args.timeout)
    if proc.returncode != 0:
        sys.exit("FAIL: %s exited with %d:\n%s" % (" ".join(cmd), proc.returncode,
                                                   proc.stdout[-4000:]))
    return proc.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--liggghts", required=True)
    p.add_argument("--movbed", required=True)
    p.add_argument("--mpiexec", required=True)
    p.add_argument("--mpiexec-flags", default="", help="extra flags, space separated")
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--tutorial", required=True, help="folder of the stock tutorial")
    p.add_argument("--script", required=True, help="input script inside the folder")
    p.add_argument("--scale", type=float, default=1.0, help="factor on every run length")
    p.add_argument("--thermo", type=int, default=None, help="thermo output interval")
    p.add_argument("--min-rows", type=int, default=5, help="fewest thermo data rows accepted")
    p.add_argument("--workdir", default=".")
    p.add_argument("--timeout", type=float, default=900)
    p.add_argument("--pgs", action="store_true", help="movbed runs the script switched to pgs")
    p.add_argument("--pgs-options", default="", help="keywords added to fix multisphere/pgs")
    args = p.parse_args()
    args.mpiexec_flags = args.mpiexec_flags.split()

    with open(os.path.join(args.tutorial, args.script)) as f:
        text = shorten(f.read(), args.scale, args.thermo, args.np)
    screens = {}
    for name, exe in (("liggghts", args.liggghts), ("movbed", args.movbed)):
        script = to_pgs(text, args.pgs_options) if name == "movbed" and args.pgs else text
        screens[name] = run_case(exe, args, os.path.join(args.workdir, name), script, args.script)

    ref, new = thermo_lines(screens["liggghts"]), thermo_lines(screens["movbed"])
    data_rows = sum(1 for r in ref if not r.startswith("Step"))
    print("%s at np%d: %d thermo rows from liggghts, %d from movbed"
          % (args.script, args.np, len(ref), len(new)))
    if data_rows < args.min_rows:
        sys.exit("FAIL: only %d thermo data rows (need %d): the shortened run is too short"
                 % (data_rows, args.min_rows))
    if "movbed: registered" not in screens["movbed"]:
        sys.exit("FAIL: the movbed run did not report its style registration")
    if ref != new:
        diff = "\n".join(difflib.unified_diff(ref, new, "liggghts", "movbed", lineterm=""))
        sys.exit("FAIL: thermo output differs\n" + diff[:6000])
    print("PASS: identical thermo output")


if __name__ == "__main__":
    main()
