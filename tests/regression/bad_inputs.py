#!/usr/bin/env python3
"""Every keyword of every movbed command refuses bad input cleanly (table bad_inputs.txt).

For each line of the table: run the script (after a prelude: a 1 m box of sphere atoms and
the pair gran materials) and require a LIGGGHTS ERROR matching the expected regex, a non-zero
exit status and no crash (no signal, no segfault or abort message). Then, for each command,
read its keyword list from its own unknown-keyword error ("allowed: ...") and fail if a keyword
has no line in the table: a new keyword without validation is caught here.

Usage: bad_inputs.py --movbed EXE [--table bad_inputs.txt] [--work DIR]
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PRELUDE = ("units si\natom_style sphere\natom_modify map array sort 0 0\nnewton off\n"
           "communicate single vel yes\nregion r block 0 1 0 1 0 1 units box\ncreate_box 1 r\n"
           "neighbor 0.01 bin\n"
           "fix m1 all property/global youngsModulus peratomtype 5e7\n"
           "fix m2 all property/global poissonsRatio peratomtype 0.25\n"
           "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5\n"
           "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n")
MACROS = {"{fluid}": "fix f all movbed/fluid cells 8 8 8", "{run}": "timestep 0.01\nrun 1",
          "{pgs}": "pair_style none\nfix c all multisphere/pgs"}
# How to ask each command for its keywords, and its positional arguments (no "allowed" list).
ASK = {"fluid": "{fluid} zzz_unknown 1\n{run}", "pgs": "{pgs} zzz_unknown 1",
       "check/timestep/pgs": "fix ts all check/timestep/pgs 10 0.1 0.1 zzz_unknown 1",
       "clump/local": "{pgs}\ncompute cl all clump/local zzz_unknown"}
POSITIONAL = {"check/timestep/pgs": ["nevery", "fraction_r", "fraction_h"]}
CRASH = re.compile(r"Segmentation fault|core dumped|terminate called|Aborted|signal \d+")


def expand(script):
    for key, text in MACROS.items():
        script = script.replace(key, text)
    return script.replace("\\n", "\n")


def run(movbed, work, name, script):
    path = os.path.join(work, "in." + name)
    with open(path, "w") as f:
        f.write(PRELUDE + expand(script) + "\n")
    proc = subprocess.run([movbed, "-in", os.path.basename(path), "-log", "none", "-echo", "none"],
                          cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          errors="replace", timeout=120)
    return proc.returncode, proc.stdout


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--movbed", required=True)
    p.add_argument("--table", default=os.path.join(HERE, "bad_inputs.txt"))
    p.add_argument("--work", default=".")
    args = p.parse_args()
    args.movbed = os.path.abspath(args.movbed)
    os.makedirs(args.work, exist_ok=True)
    rows = []
    with open(args.table) as f:
        for number, line in enumerate(f, 1):
            if not line.strip() or line.startswith("#"):
                continue
            parts = [x.strip() for x in line.rstrip("\n").split(" | ")]
            if len(parts) != 4:
                sys.exit("bad_inputs.py: %s:%d: expected 'command | keyword | script | regex'"
                         % (args.table, number))
            rows.append(parts)
    problems = []
    for k, (command, keyword, script, regex) in enumerate(rows):
        rc, out = run(args.movbed, args.work, "row%02d" % k, script)
        errors = [l for l in out.splitlines() if "ERROR" in l]
        what = "%s %s (%s)" % (command, keyword, script)
        if rc == 0:
            problems.append("%s: accepted (exit 0)" % what)
        elif rc < 0 or rc >= 128 or CRASH.search(out):
            problems.append("%s: crashed (exit %d)" % (what, rc))
        elif not any(re.search(regex, l) for l in errors):
            problems.append("%s: no ERROR matching /%s/; got: %s"
                            % (what, regex, errors[:1] or out[-300:]))
    covered = {}
    for command, keyword, _, _ in rows:
        covered.setdefault(command, set()).add(keyword)
    for command, script in ASK.items():
        rc, out = run(args.movbed, args.work, "ask_" + command.replace("/", "_"), script)
        m = re.search(r"unknown keyword 'zzz_unknown' \(allowed: ([^)]*)\)", out)
        if not m:
            problems.append("%s: no 'allowed: ...' list in its unknown-keyword error" % command)
            continue
        keywords = [w for w in re.split(r"[,\s]+", m.group(1)) if w]
        for keyword in keywords + POSITIONAL.get(command, []):
            if keyword not in covered.get(command, set()):
                problems.append("%s: keyword '%s' has no bad-input line in %s"
                                % (command, keyword, os.path.basename(args.table)))
        print("%s: %d keywords, all with bad-input lines" % (command, len(keywords))
              if all(k in covered.get(command, set()) for k in keywords) else
              "%s: %d keywords" % (command, len(keywords)))
    if problems:
        sys.exit("FAIL:\n  " + "\n  ".join(problems))
    print("PASS: %d bad inputs refused cleanly" % len(rows))


if __name__ == "__main__":
    main()
