#!/usr/bin/env bash
# bench/fluid_vs_openfoam/slosh.sh: the mechanical energy of a sloshing tank, movbed's fluid
# against OpenFOAM interFoam (Debian's openfoam 1912), side by side in one command. The tank of
# in.slosh (0.2 m x 0.15 m, quasi-2-D, open top, still water 0.10 m deep on the left half and
# 0.11 m on the right, released at rest; water 1000 kg/m^3 and 1e-3 Pa s, air 1 kg/m^3 and
# 1.48e-5 Pa s, no surface tension) has nothing that drives it: its energy above the flat rest
# state, E = KE + PE - PE_rest, can only decay. Runs, to T seconds:
#   - interFoam, the laminar damBreak tutorial's solver settings (maxCo 1, MULES), sigma 0, at
#     cells of 10 and 5 mm;
#   - movbed at 10 and 5 mm, `projections 1` (the default for the fluid alone) and 3 (what
#     coupled runs use), at cfl 1 (interFoam's maxCo, the same definition) and 0.25 (a smaller
#     step: what depends on it); and at 10 mm and cfl 1 with air 10 and 100 times denser (what
#     depends on the density ratio);
# then slosh_report.py writes twice the mean kinetic energy over windows of 0.6 s (about one
# sloshing period) over the energy the step makes available to docs/benchmarks/sloshing.md,
# with a plot, sloshing.png. Wall times are printed
# for orientation only (this scene is small; the speed comparison is run.sh's).
# Usage: bench/fluid_vs_openfoam/slosh.sh [work-folder]   (default build/bench/slosh)
# Environment: T (default 4.8 s), MOVBED (default build/bin/movbed).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
work=${1:-$root/build/bench/slosh}
movbed=${MOVBED:-$root/build/bin/movbed}
[[ "$movbed" == */* && "$movbed" != /* ]] && movbed=$PWD/$movbed  # runs cd into their folders
t_end=${T:-4.8}
[[ -x "$movbed" ]] || { echo "slosh.sh: no movbed at $movbed (scripts/build.sh first)" >&2; exit 1; }
bash "$root/scripts/install-deps.sh" --bench
export OMP_NUM_THREADS=1
source "$here/interfoam_tank.sh"
rm -rf "$work" && mkdir -p "$work"

# interfoam_slosh DIR NX NZ: the tank on NX x NZ cells (one cell of 0.01 m thick)
interfoam_slosh() {
  local dir=$1 nx=$2 nz=$3
  interfoam_tank "$dir" "$nx" "$nz" 0.2 0.15 0.01 1
  (
    cd "$dir"
    # the two water blocks (y is up in the tutorial), no surface tension (movbed has none)
    /usr/bin/python3 - <<'EOF'
path = "system/setFieldsDict"
text = open(path).read()
head = text[:text.index("regions")]
open(path, "w").write(head + """regions
(
    boxToCell { box (0 0 -1) (0.1 0.10 1); fieldValues ( volScalarFieldValue alpha.water 1 ); }
    boxToCell { box (0.1 0 -1) (0.2 0.11 1); fieldValues ( volScalarFieldValue alpha.water 1 ); }
);
""")
EOF
    sed -i 's/^sigma .*/sigma            0;/' constant/transportProperties
    sed -i -e "s|^endTime .*|endTime         $t_end;|" \
           -e 's|^writeControl .*|writeControl    adjustableRunTime;|' \
           -e 's|^writeInterval .*|writeInterval   0.02;|' \
           -e 's|^#sinclude.*sampling.*|// sampling removed by slosh.sh|' system/controlDict
    blockMesh > log.blockMesh 2>&1
    setFields > log.setFields 2>&1
    postProcess -func writeCellCentres -time 0 > log.writeCellCentres 2>&1
    local t0 t1
    t0=$(date +%s.%N)
    interFoam > log.interFoam 2>&1
    t1=$(date +%s.%N)
    grep -q '^End' log.interFoam || { echo "slosh.sh: interFoam did not finish ($dir)" >&2; exit 1; }
    awk -v a="$t0" -v b="$t1" 'BEGIN {printf "wall_s %.3f\n", b - a}' > summary.txt
  )
}

# movbed_slosh DIR DX PROJECTIONS CFL [RHO_AIR]
movbed_slosh() {
  local dir=$1 dx=$2 projections=$3 cfl=$4 rho_air=${5:-1}
  mkdir -p "$dir"
  local t0 t1
  t0=$(date +%s.%N)
  (cd "$dir" && "$movbed" -in "$here/in.slosh" -var dx "$dx" -var T "$t_end" \
     -var projections "$projections" -var cfl "$cfl" -var rho_air "$rho_air" -var out slosh -echo none \
     -log log.movbed > stdout.txt)
  t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN {printf "wall_s %.3f\n", b - a}' > "$dir/summary.txt"
}

for cells in "10 20 15" "5 40 30"; do
  read -r mm nx nz <<< "$cells"
  dx=$(awk -v m="$mm" 'BEGIN {print m / 1000}')
  echo "== interFoam, ${mm} mm cells ($nx x $nz), to $t_end s"
  interfoam_slosh "$work/interfoam_${mm}mm" "$nx" "$nz"
  for run in "1 1.0" "3 1.0" "1 0.25" "3 0.25"; do
    read -r projections cfl <<< "$run"
    echo "== movbed, ${mm} mm cells, projections $projections, cfl $cfl, to $t_end s"
    movbed_slosh "$work/movbed_${mm}mm_p${projections}_cfl${cfl}" "$dx" "$projections" "$cfl"
  done
done
for rho_air in 10 100; do
  for projections in 1 3; do
    echo "== movbed, 10 mm cells, projections $projections, cfl 1.0, air $rho_air kg/m^3, to $t_end s"
    movbed_slosh "$work/movbed_10mm_p${projections}_cfl1.0_air$rho_air" 0.01 "$projections" 1.0 "$rho_air"
  done
done
/usr/bin/python3 "$here/slosh_report.py" --workdir "$work" --out "$root/docs/benchmarks/sloshing.md"
