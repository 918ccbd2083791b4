# bench/fluid_vs_openfoam/interfoam_tank.sh (sourced by interfoam.sh and slosh.sh): a tank case
# for interFoam from Debian's laminar damBreak tutorial.
#   interfoam_tank DIR NX NY X Y Z SCALE
# copies the tutorial into DIR (new or empty) and replaces its mesh by one block of NX x NY x 1
# cells, X x Y x Z before the blockMesh scale SCALE (m after it; y up): walls left, right and
# below, the tutorial's atmosphere patch on top, the front and back faces to its defaultFaces
# patch (type empty). 0/alpha.water is the tutorial's empty field, to be set by setFields.
# Needs openfoam-examples (scripts/install-deps.sh --bench).
interfoam_tank() {
  local dir=$1 nx=$2 ny=$3 x=$4 y=$5 z=$6 scale=$7 tut
  export WM_PROJECT_DIR=/usr/share/openfoam # enough for the binaries; Debian's etc/bashrc is broken
  tut=$(dpkg -L openfoam-examples | grep '/interFoam/laminar/damBreak/damBreak$' || true)
  [[ -d "$tut" ]] || { echo "interfoam_tank: no damBreak tutorial (install-deps.sh --bench)" >&2; return 1; }
  mkdir -p "$dir"
  cp -r "$tut"/. "$dir"/
  chmod -R u+w "$dir"
  rm -f "$dir/Allrun" "$dir/Allclean"
  cp "$dir/0/alpha.water.orig" "$dir/0/alpha.water"
  cat > "$dir/system/blockMeshDict" <<END
FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
scale $scale;
vertices ( (0 0 0) ($x 0 0) ($x $y 0) (0 $y 0) (0 0 $z) ($x 0 $z) ($x $y $z) (0 $y $z) );
blocks ( hex (0 1 2 3 4 5 6 7) ($nx $ny 1) simpleGrading (1 1 1) );
edges ();
boundary
(
    leftWall   { type wall;  faces ((0 4 7 3)); }
    rightWall  { type wall;  faces ((1 2 6 5)); }
    lowerWall  { type wall;  faces ((0 1 5 4)); }
    atmosphere { type patch; faces ((3 7 6 2)); }
);
mergePatchPairs ();
END
}
