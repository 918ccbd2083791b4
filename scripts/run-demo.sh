#!/usr/bin/env bash
# Fresh machine to picture: installs the Debian packages, builds movbed and runs the demo, a short
# movable-bed channel (cases/channel: about 1,100 gravel clumps of three sizes and four shapes,
# packed with LIGGGHTS insertion, under a turbulent free-surface flow at 2 ranks), which writes
# build/cases/channel/{transport.csv,transport.png,bed.png,flow.png,summary.txt} and prints the
# per-size transport table and the wall time per simulated second.
# Environment as cases/channel/run.sh (NP, T, ...); the demo's defaults: NP=2, T=6.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
NP=${NP:-2} T=${T:-6} "$root/cases/channel/run.sh" "$@"
