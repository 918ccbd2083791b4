#!/usr/bin/env bash
# The seed's full-size movable-bed channel (Fukuda & Fukuoka's numerical flume): 15.53 m long,
# 1.8 m wide, 0.87 m tall, cells of 0.01 m (1553 x 180 x 87 = 24,319,980 cells, the seed's
# count), 20 clump templates (40, 50, 70, 90, 120 mm x 4 shapes, grading.txt), a bed of
# 0.062 m (about 33,500 clumps), open flume: 0.5 m^3/s of water enters upstream above the bed,
# leaves downstream over the sill, slope 0.06, Smagorinsky LES, 400 s of flow.
# It is cases/channel/run.sh with the seed's sizes (that script's README tells the outputs).
# Usage: cases/seed_channel/run.sh [output-folder]     (default: build/cases/seed_channel)
# Environment: as cases/channel/run.sh; defaults here NP=2, T=400, and the seed's geometry.
# A cluster: cases/seed_channel/seed_channel.slurm. The cost: project_cost.py.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/build/cases/seed_channel}
export GRADING=${GRADING:-$here/grading.txt}
export L=${L:-15.53} W=${W:-1.8} H=${H:-0.87} BED=${BED:-0.062} DX=${DX:-0.01}
export SETUP=${SETUP:-open} Q=${Q:-0.5} DEPTH=${DEPTH:-0.17} S=${S:-0.06} T=${T:-400}
export NP=${NP:-2} SETTLE=${SETTLE:-0.5} SEED=${SEED:-314606869} POUR=${POUR:-0.2}
export MATERIALS=${MATERIALS:-$here/materials.in}
exec "$root/cases/channel/run.sh" "$out"
