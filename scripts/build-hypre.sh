#!/usr/bin/env bash
# Builds hypre with OpenMP from Debian's own source package, the version of the installed
# libhypre-dev, into ${MOVBED_PREFIX:-/opt/movbed}/hypre-<version>-openmp (idempotent; called by
# scripts/install-deps.sh). Debian's binary libhypre is built without OpenMP, so with it the
# pressure solve, more than half of the fluid's time, runs on one thread whatever `threads` says.
#
# movbed links both: Debian's shared library for one thread (hypre's OpenMP loops cost about
# 1 us each even on one thread, more than a small grid's coarse levels take to compute), and
# this one for more. To let both live in one binary this build is a static archive whose every
# global symbol is renamed with the prefix movbed_omp_ (objcopy --redefine-syms), with
# include/movbed_omp_names.h, the #defines that rename hypre's names in the one source file
# that includes hypre (fluid/src/pressure/pressure_hypre.cpp, compiled once per build).
# CMake (cmake/FindHYPRE.cmake) takes it when it exists.
#
# The source comes from the Debian archive (a deb-src entry for the system's suite is added to
# /etc/apt/sources.list.d/movbed-deb-src.sources when apt has none). Only the upstream tarball is
# built: Debian's patches concern BLAS/LAPACK, SuperLU and library names, not the Struct solvers.
# Without network or on failure this prints a warning and exits 0: movbed then builds against
# Debian's serial hypre alone and says so at configure time.
set -euo pipefail

prefix_root=${MOVBED_PREFIX:-/opt/movbed}
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi

warn() {
  echo "build-hypre: WARNING: $*" >&2
  echo "build-hypre: movbed will use Debian's hypre (pressure solve on one thread)" >&2
  exit 0
}

version=$(dpkg-query -W -f='${Version}' libhypre-dev 2>/dev/null) ||
  warn "libhypre-dev is not installed"
upstream=${version%%-*}
dest=$prefix_root/hypre-$upstream-openmp
if [[ -f "$dest/.movbed-built" ]]; then
  echo "build-hypre: hypre $upstream with OpenMP already in $dest"
  exit 0
fi

if ! apt-cache showsrc "hypre=$version" 2>/dev/null | grep -q "^Package: hypre"; then
  codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
  echo "build-hypre: adding a deb-src entry for $codename main"
  printf '%s\n' "Types: deb-src" "URIs: http://deb.debian.org/debian" "Suites: $codename" \
    "Components: main" "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" |
    "${sudo_cmd[@]}" tee /etc/apt/sources.list.d/movbed-deb-src.sources >/dev/null
  "${sudo_cmd[@]}" apt-get update -q >/dev/null || warn "apt-get update failed"
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "build-hypre: fetching the source of hypre $version"
(cd "$work" && apt-get source --download-only -q "hypre=$version" >/dev/null 2>&1) ||
  warn "apt-get source hypre=$version failed"
tar xzf "$work/hypre_$upstream.orig.tar.gz" -C "$work" || warn "cannot unpack the source"
src=$(find "$work" -maxdepth 2 -type d -name src -path "*hypre*" | head -n 1)
[[ -n "$src" ]] || warn "no src/ folder in the hypre source"

echo "build-hypre: building hypre $upstream with OpenMP into $dest (about 2 minutes on 2 cores)"
log=$work/build.log
(
  cd "$src"
  ./configure --prefix="$dest" --with-openmp --disable-fortran --without-fei --without-mli \
    CC=mpicc CXX=mpicxx CFLAGS="-O3 -fPIC -fopenmp" CXXFLAGS="-O3 -fPIC -fopenmp" LDFLAGS=-fopenmp
  make -j"$(nproc)"
  "${sudo_cmd[@]}" make install
) >"$log" 2>&1 || {
  tail -n 20 "$log" >&2
  warn "the hypre build failed (log above)"
}
grep -q "define HYPRE_USING_OPENMP 1" "$dest/include/HYPRE_config.h" ||
  warn "the build in $dest has no OpenMP"

# every global symbol the archive defines gets the prefix movbed_omp_
archive=$dest/lib/libHYPRE.a
nm -g --defined-only "$archive" 2>/dev/null |
  awk 'NF == 3 && $2 ~ /^[A-Z]$/ && $2 != "U" {print $3}' | sort -u >"$work/symbols"
[[ -s "$work/symbols" ]] || warn "no symbols in $archive"
awk '{print $1 " movbed_omp_" $1}' "$work/symbols" >"$work/rename"
"${sudo_cmd[@]}" objcopy --redefine-syms="$work/rename" "$archive" \
  "$dest/lib/libHYPRE_movbed_omp.a" || warn "objcopy could not rename the symbols"
"${sudo_cmd[@]}" rm -f "$archive"  # nothing may link the copy with the original names
{
  echo "// Written by scripts/build-hypre.sh: hypre's names, as renamed in libHYPRE_movbed_omp.a."
  echo "// Include before any hypre header (gcc -include)."
  grep -i '^_*hypre_' "$work/symbols" | awk '{print "#define " $1 " movbed_omp_" $1}'
} | "${sudo_cmd[@]}" tee "$dest/include/movbed_omp_names.h" >/dev/null
"${sudo_cmd[@]}" touch "$dest/.movbed-built"
echo "build-hypre: done ($dest: lib/libHYPRE_movbed_omp.a, $(wc -l <"$work/symbols") symbols renamed)"
