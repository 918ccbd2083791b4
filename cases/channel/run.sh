#!/usr/bin/env bash
# The movbed channel: packs and settles the gravel bed (in.channel.setup), floods it and runs
# the coupled flow (in.channel: the recirculating flume, or the open one with inflow, outflow
# and an optional feed), then draws and tabulates the transport (tools/channel_post.py).
# Usage: cases/channel/run.sh [output-folder]          (default: build/cases/channel)
# Environment: MOVBED (executable, default build/bin/movbed), NP (ranks, default 2),
#   T (s of flow, default 3), S (bed slope, default 0.04), DEPTH (water depth over the bed
#   surface, m, default 0.11), DX (fluid cell, m, default 0.015), SETTLE (s, default 0.6),
#   GRADING (the grading file, default cases/channel/grading.txt), LES (smagorinsky or none),
#   EVERY (DEM steps per coupling block, default 400: 30 ms, split into intervals of one fluid
#   step each, about 3 ms here), L (flume length, m, default 0.9), SETUP (recirculating or
#   open), and for the open flume Q (m^3/s; default: the discharge of the rough log law,
#   Keulegan, at DEPTH and S) and FEED (kg/s of gravel re-inserted upstream, default 0).
#   Geometry of the bed: W (width, m, 0.36), H (box height, m, 0.24), BED (bed thickness, m,
#   0.06), POUR (top of the pour region, m, default H - 0.01), SEED (the insertion's prime).
#   MATERIALS (the contact properties and DEM step, default cases/channel/materials.in).
#   ZRANGE (the fluid's z range, "z_lo z_hi" in m, or auto: half the largest grain below the
#   bed surface to half the depth above the water surface; default the whole box height).
#   FIXED=1: the bed held at rest through the flow (fix_modify clumps freeze yes): the flow
#   resistance of the fixed bed, no transport.
#   CLUMP_OPTIONS: more fix multisphere/pgs keywords for the coupled flow (e.g. "sleep yes":
#   resting clumps put to sleep; docs/commands/fix_multisphere_pgs.md).
#   FROM=folder: instead of a poured bed, the bed that an earlier run in that folder left (its
#   flow.restart), settled again for SETTLE s (in.channel.resettle): a water-worked bed, for
#   example for FIXED=1 (same grading and SETUP as that run; not with SKIP_SETUP=1).
#   LAUNCH (the MPI launcher and its rank option, default "mpirun -np NP"; "srun" on Slurm).
#   For tests and studies: SKIP_SETUP=1 (reuse the output folder's bed.restart and
#   post/settle_clumps.txt), FLOW_VARS (more -var pairs for in.channel, split at blanks),
#   POST=0 (no post-processing).
# Writes in the output folder: transport.csv, transport.png, bed.png, flow.png, summary.txt,
# the LIGGGHTS logs (log.setup, log.flow) and post/ (clump snapshots, fluid fields).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/build/cases/channel}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-2}
T=${T:-3}
S=${S:-0.04}
depth=${DEPTH:-0.11}
dx=${DX:-0.015}
settle=${SETTLE:-0.6}
grading=${GRADING:-$here/grading.txt}
les=${LES:-smagorinsky}
length=${L:-0.9}
setup=${SETUP:-recirculating}
feed=${FEED:-0}
case "$setup" in
  recirculating) xb=p ends=0 ;;
  open) xb=f ends=1 ;;
  *) echo "run.sh: SETUP must be recirculating or open, got '$setup'" >&2; exit 1 ;;
esac
every=${EVERY:-400}
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
py=/usr/bin/python3
mkdir -p "$out/post" "$out/data"
cp "$here"/in.channel* "$here"/channel_*.in "$root"/cases/packing/pair_*.in "$out/"
cp "${MATERIALS:-$here/materials.in}" "$out/materials.in"
cp "$root"/cases/packing/data/*.multisphere "$out/data/"
from=""
if [[ -n "${FROM:-}" ]]; then
  [[ "${SKIP_SETUP:-0}" == 1 ]] && {
    echo "run.sh: FROM= and SKIP_SETUP=1 exclude each other (a bed from an earlier run, or this" \
      "folder's bed.restart): give one" >&2
    exit 1; }
  [[ -d "$FROM" ]] || { echo "run.sh: FROM=$FROM is not a folder (an earlier run's)" >&2; exit 1; }
  from=$(cd "$FROM" && pwd)
fi
cd "$out"
rm -f post/clumps.txt post/flow_*.h5 post/flow.xdmf
$py "$root/tools/channel_templates.py" "$grading" --out . \
  --shapes data/rod.multisphere data/disc.multisphere data/block.multisphere data/irregular.multisphere
start=$(date +%s)
if [[ "${SKIP_SETUP:-0}" == 1 ]]; then
  [[ -f bed.restart && -f post/settle_clumps.txt ]] ||
    { echo "run.sh: SKIP_SETUP=1 needs bed.restart and post/settle_clumps.txt in $out" >&2; exit 1; }
  echo "channel: the bed of $out/bed.restart"
elif [[ -n "$from" ]]; then
  [[ -f "$from/flow.restart" && -f "$from/classes.csv" ]] || {
    echo "run.sh: FROM=$from needs the flow.restart and classes.csv of a finished run" >&2
    exit 1; }
  cmp -s "$from/classes.csv" classes.csv || {
    echo "run.sh: FROM=$from was run with other clump templates (its classes.csv differs)" >&2
    exit 1; }
  cp "$from/flow.restart" from.restart
  rm -f bed.restart
  echo "channel: the bed that the run in $from left, settled again (${settle} s, 1 rank)"
  "$movbed" -in in.channel.resettle -var settle "$settle" -var ends "$ends" -echo none \
    -log log.setup | grep -E --line-buffered "ERROR|WARNING: fix" || true
  [[ -f bed.restart ]] || { echo "run.sh: in.channel.resettle failed (log.setup)" >&2; exit 1; }
else
  echo "channel: packing and settling the bed (${settle} s, 1 rank)"
  setup_vars=(-var settle "$settle" -var L "$length" -var xb "$xb" -var ends "$ends")
  [[ -n "${W:-}" ]] && setup_vars+=(-var W "$W")
  [[ -n "${H:-}" ]] && setup_vars+=(-var H "$H")
  [[ -n "${BED:-}" ]] && setup_vars+=(-var bed "$BED")
  [[ -n "${POUR:-}" ]] && setup_vars+=(-var pour_top "$POUR")
  [[ -n "${SEED:-}" ]] && setup_vars+=(-var seed "$SEED")
  "$movbed" -in in.channel.setup "${setup_vars[@]}" -echo none -log log.setup \
    | grep -E --line-buffered "inserted [0-9]+ particle|ERROR|WARNING: fix"
fi
# the bed surface from the settled clumps: the mean top of the highest clump per 60 mm column
read -r z_bed level ustar z0 q_log r_max d_max < <($py - "$depth" "$S" <<'PY'
import csv, math, sys
import numpy as np
depth, slope = float(sys.argv[1]), float(sys.argv[2])
classes = list(csv.DictReader(open("classes.csv")))
sizes = {int(r["type"]): float(r["size_mm"]) / 1000 for r in classes}
r_max = max(float(r["r_max_m"]) for r in classes)
lines = open("post/settle_clumps.txt").read().split("\n")
n = int(lines[3])
rows = np.array([l.split() for l in lines[9:9 + n]], dtype=float)
x0, x1 = (float(v) for v in lines[5].split()[:2]); y0, y1 = (float(v) for v in lines[6].split()[:2])
d = max(sizes.values())
nx, ny = max(1, int((x1 - x0) / d)), max(1, int((y1 - y0) / d))
top = {}
for r in rows:
    key = (int((r[3] - x0) / (x1 - x0) * nx) % nx, int((r[4] - y0) / (y1 - y0) * ny) % ny)
    top[key] = max(top.get(key, 0.0), r[5] + 0.5 * sizes[int(r[1])])
# the bed surface a quarter of the largest size below the mean top of the surface grains
z_bed = float(np.mean(list(top.values()))) - 0.25 * d
ustar = math.sqrt(9.81 * depth * slope)
d84 = sorted(sizes.values())[-1]
# the unit discharge of the rough log law (Keulegan 1938, ks = 2 D84): the open flume's default
q = ustar * depth * (6.25 + 5.75 * math.log10(depth / (2 * d84)))
print("%.4f %.4f %.4f %.5f %.5f %.5f %.4f" % (z_bed, z_bed + depth, ustar, 2 * d84 / 30, q, r_max,
                                              d))
PY
)
echo "channel: bed surface at z = $z_bed m, water surface at $level m, slope $S, log-law start" \
     "u* $ustar m/s, z0 $z0 m"
# the box (in.channel.setup's defaults unless W, H are given)
width=${W:-$(grep -m1 -oE "^variable +W index [0-9.e+-]+" in.channel.setup | awk '{print $4}')}
height=${H:-$(grep -m1 -oE "^variable +H index [0-9.e+-]+" in.channel.setup | awk '{print $4}')}
open_vars=()
if [[ "$setup" == open ]]; then
  Q=${Q:-$(awk -v q="$q_log" -v w="$width" 'BEGIN {printf "%.5f", q * w}')}
  # the downstream sill: a plane at x = L from the floor up to the bed surface (two triangles)
  $py - "$length" "$width" "$z_bed" > sill.stl <<'PY'
import sys
x, w, z = (float(v) for v in sys.argv[1:4])
print("solid sill")
for tri in (((x, 0, 0), (x, w, 0), (x, w, z)), ((x, 0, 0), (x, w, z), (x, 0, z))):
    print(" facet normal -1 0 0\n  outer loop")
    for p in tri:
        print("   vertex %.6f %.6f %.6f" % p)
    print("  endloop\n endfacet")
print("endsolid sill")
PY
  open_vars=(-var z_bed "$z_bed" -var feed "$feed"
             -var fluidbc "boundary xlo inflow discharge $Q depth $level bottom $z_bed boundary xhi outflow")
  echo "channel: open flume: inflow $Q m^3/s above the bed, outflow over a sill at z = $z_bed m," \
       "feed $feed kg/s"
fi
# the fluid only where the water moves (fix movbed/fluid zrange): ZRANGE=auto from half the
# largest grain below the bed surface to half the depth above the water surface, on cell faces
auto_zrange=$(awk -v b="$z_bed" -v l="$level" -v d="$d_max" -v h="$depth" -v dx="$dx" \
  -v top="$height" 'BEGIN {lo = int((b - d / 2) / dx) * dx; if (lo < 0) lo = 0
          hi = int((l + h / 2) / dx + 1 - 1e-9) * dx; if (hi > top) hi = top
          printf "%.6g %.6g", lo, hi}')
zrange=${ZRANGE:-}
[[ "$zrange" == auto ]] && zrange=$auto_zrange
zrange_var=()
if [[ -n "$zrange" ]]; then
  zrange_var=(-var zrange "zrange $zrange")
  echo "channel: the fluid spans z = ${zrange/ / .. } m of the box (zrange)"
fi
echo "channel: $T s of coupled flow at $np rank(s), cells of $dx m, LES $les, every $every"
${LAUNCH:-mpirun -np $np} "$movbed" -in in.channel -var T "$T" -var S "$S" -var dx "$dx" \
  -var les "$les" -var every "$every" -var setup "$setup" -var rmax "$r_max" "${open_vars[@]}" \
  -var fixed "${FIXED:-0}" -var clumpopts "${CLUMP_OPTIONS:-}" "${zrange_var[@]}" \
  ${FLOW_VARS:-} \
  -var level "$level" -var flow "initial_flow log $ustar $z0 $z_bed" -echo none -log log.flow \
  | grep -E --line-buffered "^fluid step|^fix movbed|^fix multisphere/pgs: [0-9]+ clumps|ERROR|WARNING"
wall=$(( $(date +%s) - start ))
[[ "${POST:-1}" == 0 ]] && exit 0
dt=$(grep -m1 -oE "^variable +dt index [0-9.e+-]+" materials.in | awk '{print $4}')
post_open=()
[[ "$setup" == open ]] && post_open=(--open)
$py "$root/tools/channel_post.py" . --slope "$S" --dt "$dt" "${post_open[@]}" \
  --title "movbed channel: S = $S, cells of $dx m, $np rank(s)"
echo "channel: $wall s of wall time for $T s of flow and the set-up ($(awk -v w="$wall" -v t="$T" \
  'BEGIN {printf "%.0f", w / t}') s per simulated second); plots in $out"
# what the scene switch (the fluid's z range) saves here, and what bench/channel/scene.sh measured
# it to save and cost at the demo's settings (docs/benchmarks/channel_scene.md)
read -r lo hi < <(echo "$auto_zrange")
awk -v L="$length" -v w="$width" -v top="$height" -v dx="$dx" -v lo="$lo" -v hi="$hi" \
    -v used="${zrange:-whole}" 'BEGIN {
  n = int(L / dx + 0.5) * int(w / dx + 0.5); full = n * int(top / dx + 0.5)
  cut = n * int((hi - lo) / dx + 0.5)
  printf "channel: scene switch zrange (%s here): the whole box %d cells, " \
         "ZRANGE=auto (z = %s .. %s m) %d cells, %.0f %% fewer\n", \
    used == "whole" ? "off" : "on", full, lo, hi, cut, 100 * (1 - cut / full) }'
bench_table=$root/docs/benchmarks/channel_scene.md
if [[ -f "$bench_table" ]]; then
  grep -m1 "^| zrange auto" "$bench_table" | awk -F'|' '{for (i = 1; i <= NF; i++) gsub(/^ +| +$/, "", $i)
    printf "channel: measured by bench/channel/scene.sh (the demo at 15 mm, " \
           "docs/benchmarks/channel_scene.md): speed-up %s, U/u* %s, depth %s, " \
           "transport of the mixture %s kg/s/m\n", $5, $6, $7, $11}'
fi
