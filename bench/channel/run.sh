#!/usr/bin/env bash
# Speed against error of the channel demo's resolution (issue 12): cases/channel (recirculating,
# the demo's bed, packed once) at fluid cells of D_min/2, D_min/4 (the seed's) and D_min/6
# (D_min = 30 mm: 15, 7.5 and 5 mm), T s of flow each from the same bed and log-law start, at
# NP ranks; prints and writes docs/benchmarks/channel.md: per resolution the cells, the wall
# time per simulated second, U/u*, and the per-size transport.
# Environment: MOVBED, NP (2), T (s of flow per resolution, default 1), DXS (the cells, m,
# default "0.015 0.0075 0.005"), WORK (default build/bench/channel), TABLE_ONLY=1 (the table
# from the runs already in WORK, post-processed again).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/common.sh"
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
work=${WORK:-$root/build/bench/channel}
np=${NP:-2}
T=${T:-1}
dxs=${DXS:-0.015 0.0075 0.005}
mkdir -p "$work"
first=""
[[ "${TABLE_ONLY:-0}" == 1 ]] && run_dxs="" || run_dxs=$dxs
for dx in $run_dxs; do
  folder="$work/dx_$dx"
  mkdir -p "$folder/post"
  if [[ -n "$first" ]]; then
    cp "$first/bed.restart" "$folder/"
    cp "$first/post/settle_clumps.txt" "$folder/post/"
  fi
  echo "bench/channel: cells of $dx m -> $folder"
  MOVBED=$movbed NP=$np T=$T DX=$dx SKIP_SETUP=$([[ -n "$first" ]] && echo 1 || echo 0) \
    "$root/cases/channel/run.sh" "$folder" > "$folder/run.log" 2>&1 ||
    { tail -20 "$folder/run.log"; exit 1; }
  [[ -z "$first" ]] && first=$folder
done
if [[ "${TABLE_ONLY:-0}" == 1 ]]; then
  for dx in $dxs; do repost "$work/dx_$dx" "cells of $dx m"; done
fi
/usr/bin/python3 - "$work" "$np" "$T" "$root/docs/benchmarks/channel.md" $dxs <<'PY'
import json, os, re, sys
work, np_, T, out = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
dxs = sys.argv[5:]
rows = []
for dx in dxs:
    folder = os.path.join(work, "dx_%s" % dx)
    r = json.load(open(os.path.join(folder, "summary.json")))
    log = open(os.path.join(folder, "log.flow")).read()
    grid = re.search(r"fix movbed/fluid: (\d+) x (\d+) x (\d+) cells", log).groups()
    nx, ny, nz = (int(v) for v in grid)
    loop = float(re.findall(r"Loop time of ([0-9.e+-]+) on", log)[-1])
    rows.append((float(dx), nx * ny * nz, loop / T, r))
sizes = rows[0][3]["sizes_mm"]
lines = ["# Channel: speed against resolution", "",
         "Written by `bench/channel/run.sh` (cases/channel, recirculating, the demo's bed of "
         "%d clumps, %g s of flow from the same bed and log-law start, %d ranks, LES, THINC). "
         "Wall time is the coupled loop's (LIGGGHTS loop time) per simulated second; the "
         "transport is the mean over the second half of the run, the U/u* of its last field. "
         "A few seconds of flow leave the transport a matter of a few grains: the table is the "
         "cost of each resolution and the first look at what it changes, not converged rates."
         % (rows[0][3]["clumps"], T, np_), "",
         "| cells (m) | D_min/dx | cells | wall s per simulated s | U/u* | Ferguson | "
         + " | ".join("%g mm (kg/s/m)" % s for s in sizes) + " | all (kg/s/m) |",
         "|" + "---|" * (7 + len(sizes))]
for dx, cells, per, r in rows:
    lines.append("| %g | %.0f | %d | %.0f | %.2f | %.2f | " % (dx, 0.030 / dx, cells, per,
                                                              r["U_over_ustar"], r["ferguson"])
                 + " | ".join("%.3g" % v for v in r["transport_kg_s_m"])
                 + " | %.3g |" % r["transport_total_kg_s_m"])
text = "\n".join(lines)
print(text)
open(out, "w").write(text + "\n")
PY
