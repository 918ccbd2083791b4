#!/usr/bin/env bash
# Model only what the scene needs (issue 12): the channel demo (cases/channel, recirculating,
# the demo's bed, packed once) with the fluid over the whole box and with the fluid only where
# the water moves (ZRANGE=auto: fix movbed/fluid zrange from half the largest grain below the
# bed surface to half the depth above the water surface), T s of flow each from the same bed
# and log-law start, at NP ranks, REPEAT times alternating (full, zrange, full, zrange, ...).
# Prints and writes docs/benchmarks/channel_scene.md: per variant the cells, the wall time per
# simulated second (each repeat), the speed-up against the full box (its spread over the
# repeats), and the error the switch costs: U/u*, depth and per-size transport against the full
# box's run, and whether the repeats of one variant write identical clump snapshots.
# Environment: MOVBED, NP (2), T (s of flow, default 4), REPEAT (2), WORK (build/bench/channel),
# TABLE_ONLY=1 (the table from the runs already in WORK, post-processed again).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed
[[ -x "$movbed" ]] || { echo "scene.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
work=${WORK:-$root/build/bench/channel}/scene
np=${NP:-2}
T=${T:-4}
repeat=${REPEAT:-2}
mkdir -p "$work"
first=""
[[ "${TABLE_ONLY:-0}" == 1 ]] && repeat_runs=0 || repeat_runs=$repeat
for r in $(seq 1 "$repeat_runs"); do
  for variant in full zrange; do
    folder="$work/${variant}_$r"
    mkdir -p "$folder/post"
    if [[ -n "$first" ]]; then
      cp "$first/bed.restart" "$folder/"
      cp "$first/post/settle_clumps.txt" "$folder/post/"
    fi
    zr=""
    [[ "$variant" == zrange ]] && zr=auto
    echo "bench/channel/scene: $variant, repeat $r -> $folder"
    MOVBED=$movbed NP=$np T=$T ZRANGE=$zr SKIP_SETUP=$([[ -n "$first" ]] && echo 1 || echo 0) \
      "$root/cases/channel/run.sh" "$folder" > "$folder/run.log" 2>&1 ||
      { tail -20 "$folder/run.log"; exit 1; }
    [[ -z "$first" ]] && first=$folder
  done
done
if [[ "${TABLE_ONLY:-0}" == 1 ]]; then
  for folder in "$work"/*_[0-9]*; do repost "$folder" "$(basename "$folder")"; done
fi
/usr/bin/python3 - "$work" "$np" "$T" "$repeat" "$root/docs/benchmarks/channel_scene.md" <<'PY'
import json, os, re, statistics, sys
work, np_, T, repeat, out = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]


def load(variant, r):
    folder = os.path.join(work, "%s_%d" % (variant, r))
    summary = json.load(open(os.path.join(folder, "summary.json")))
    log = open(os.path.join(folder, "log.flow")).read()
    nx, ny, nz = (int(v) for v in re.search(r"fix movbed/fluid: (\d+) x (\d+) x (\d+) cells", log).groups())
    loop = float(re.findall(r"Loop time of ([0-9.e+-]+) on", log)[-1])
    clumps = open(os.path.join(folder, "post", "clumps.txt")).read()
    return {"cells": nx * ny * nz, "nz": nz, "per_s": loop / T, "s": summary, "clumps": clumps}


runs = {v: [load(v, r) for r in range(1, repeat + 1)] for v in ("full", "zrange")}
full = runs["full"][0]
sizes = full["s"]["sizes_mm"]
ratios = [a["per_s"] / b["per_s"] for a, b in zip(runs["full"], runs["zrange"])]
lines = ["# Channel: model only what the scene needs", "",
         "Written by `bench/channel/scene.sh` (cases/channel, recirculating, the demo's bed of %d "
         "clumps, cells of 15 mm, %g s of flow from the same bed and log-law start, %d ranks of "
         "this shared 2-core machine, %d repeats alternating full and zrange). `zrange`: fix "
         "movbed/fluid `zrange` from half the largest grain below the bed surface to half the "
         "depth above the water surface (cases/channel `ZRANGE=auto`); below it the bed's "
         "resting layers get the still water's buoyancy and no drag. Wall time: LIGGGHTS' loop time per simulated second, "
         "each repeat. Errors: against the full box's first run (U/u*, depth h of the last "
         "field; transport: the mean over the second half of the run, kg/s/m)."
         % (full["s"]["clumps"], T, np_, repeat), "",
         "| fluid | cells | wall s per simulated s | speed-up | U/u* | h (m) | "
         + " | ".join("%g mm" % s for s in sizes) + " | all | repeats identical |",
         "|" + "---|" * (8 + len(sizes))]
for variant, rs in runs.items():
    first = rs[0]
    same = all(r["clumps"] == first["clumps"] for r in rs[1:])
    if variant == "full":
        speed = "1"
    else:
        speed = "%.2f (%.2f-%.2f)" % (statistics.mean(ratios), min(ratios), max(ratios))
    def err(a, b):
        return "%.3g" % a if variant == "full" else "%.3g (%+.0f %%)" % (a, 100 * (a / b - 1) if b else 0)
    s, f = first["s"], full["s"]
    lines.append("| %s | %d (%d layers) | %s | %s | %s | %s | " % (
        "whole box" if variant == "full" else "zrange auto", first["cells"], first["nz"],
        " / ".join("%.0f" % r["per_s"] for r in rs), speed,
        err(s["U_over_ustar"], f["U_over_ustar"]), err(s["depth_m"], f["depth_m"]))
        + " | ".join(err(a, b) for a, b in zip(s["transport_kg_s_m"], f["transport_kg_s_m"]))
        + " | %s | %s |" % (err(s["transport_total_kg_s_m"], f["transport_total_kg_s_m"]),
                            "-" if len(rs) == 1 else "yes" if same else "no"))
lines += ["", "A few seconds of flow leave the transport a matter of a few grains (its run-to-run "
          "scatter is the size of the difference); U/u* and h are the flow's."]
text = "\n".join(lines)
print(text)
open(out, "w").write(text + "\n")
PY
