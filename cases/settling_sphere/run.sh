#!/usr/bin/env bash
# ten Cate et al. (2002) settling sphere, coupled: the sphere's velocity and height against time
# and its peak velocity against the measurement.
# Usage: cases/settling_sphere/run.sh CASE D_OVER_DX [output-folder]
#   CASE: E1 or E4 (ten Cate's fluids), or custom (fluid from the environment: RHO_F kg/m^3,
#   MU_F Pa s; sphere and tank as ten Cate's). D_OVER_DX: cells per sphere diameter (the grid
#   fits the tank; cells of about d/D_OVER_DX). Output folder default:
#   build/cases/settling_sphere/<CASE>_n<D_OVER_DX>.
# Environment: MOVBED (default build/bin/movbed), NP (ranks, default 1), T (simulated s;
# default: until the sphere has landed), EVERY (DEM steps of 2e-4 s per coupling interval;
# default: about half the fluid's step).
# Writes velocity.csv (t,u_z), position.csv (t,z), settling.png, log.liggghts, summary.txt.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
case_name=${1:?usage: run.sh E1|E4|custom D_OVER_DX [output-folder]}
n=${2:?usage: run.sh E1|E4|custom D_OVER_DX [output-folder]}
out=${3:-$root/build/cases/settling_sphere/${case_name}_n$n}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
np=${NP:-1}
tool="/usr/bin/python3 $root/tools/settling_sphere.py"
case "$case_name" in
  E1) rho_f=970 mu_f=0.373 ;;
  E4) rho_f=960 mu_f=0.058 ;;
  custom) rho_f=${RHO_F:?custom: set RHO_F (kg/m^3)} mu_f=${MU_F:?custom: set MU_F (Pa s)} ;;
  *) echo "run.sh: CASE must be E1, E4 or custom, got '$case_name'" >&2; exit 2 ;;
esac
[[ "$n" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "run.sh: D_OVER_DX must be a number" >&2; exit 2; }
[[ -x "$movbed" ]] || { echo "run.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
if [[ $(id -u) -eq 0 ]]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
# defaults from the unbounded terminal velocity: the time to fall 0.12 m and land, and a
# coupling interval of about half the fluid step (viscous limit dx^2/(6 nu), advective
# 0.5 dx/u), and no longer than the lubrication time of the sphere at a contact (the limit
# fix movbed/fluid warns about, docs/theory/coupling.md)
u_inf=$($tool --terminal "$rho_f" "$mu_f")
read -r t_end every < <(/usr/bin/python3 - "$rho_f" "$mu_f" "$n" "$u_inf" <<'PY'
import math, sys
rho, mu, n, u = (float(x) for x in sys.argv[1:])
d, rho_p, dt_dem = 0.015, 1120.0, 2e-4
dx = d / n
dt_fluid = min(dx * dx * rho / (6 * mu), 0.5 * dx / u)
r = d / 2
lubrication = (rho_p + rho / 2) * 4 / 3 * math.pi * r ** 3 * (dx / 16) / (6 * math.pi * mu * r * r)
print("%.3f %d" % (1.2 * 0.12 / u + 0.3, max(1, round(min(0.5 * dt_fluid, lubrication) / dt_dem))))
PY
)
t_end=${T:-$t_end}
every=${EVERY:-$every}
mkdir -p "$out"
echo "settling sphere $case_name: rho_f $rho_f kg/m^3, mu_f $mu_f Pa s, D/dx $n, $t_end s," \
     "every $every, $np rank(s), output in $out"
start=$(date +%s%N)
(cd "$out" && mpirun -np "$np" "$movbed" -in "$here/in.settling_sphere" -var rho_f "$rho_f" \
   -var mu_f "$mu_f" -var n "$n" -var T "$t_end" -var every "$every" -var out settling \
   -echo none -log log.liggghts | grep -E --line-buffered "^fluid step|^fix movbed|WARNING|ERROR")
wall_ms=$(( ($(date +%s%N) - start) / 1000000 ))
result=$($tool "$out/settling_sphere.txt" --case "$case_name" --rho-f "$rho_f" --mu-f "$mu_f" \
  --out "$out" --label "movbed D/dx = $n")
echo "$result"
printf "case %s D/dx %s ranks %s wall %d.%03d s: %s\n" "$case_name" "$n" "$np" \
  $((wall_ms / 1000)) $((wall_ms % 1000)) "$result" \
  | tee "$out/summary.txt"
echo "wrote $out/velocity.csv, position.csv, settling.png"
