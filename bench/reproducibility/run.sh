#!/usr/bin/env bash
# np1 against np2 in a sloshing tank, beside a 1e-14 perturbation of np1 (issue 11, item 7):
# writes docs/benchmarks/reproducibility.md and .png. About a minute.
# Usage: MOVBED=build/bin/movbed bench/reproducibility/run.sh
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
work=${WORK:-$root/build/bench/reproducibility}
mkdir -p "$work"
/usr/bin/python3 "$here/slosh.py" --movbed "$movbed" --work "$work" --T 2 \
  --report "$root/docs/benchmarks/reproducibility.md"
