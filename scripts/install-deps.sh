#!/usr/bin/env bash
# Install every dependency of movbed from Debian 12 packages (idempotent; run as root or with sudo),
# then hypre with OpenMP from Debian's source package (scripts/build-hypre.sh).
# Usage: scripts/install-deps.sh [--bench]   (--bench also installs OpenFOAM for bench/)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

packages=(
  liggghts libliggghts-dev liggghts-doc
  openmpi-bin libopenmpi-dev
  libeigen3-dev libhdf5-openmpi-dev libhypre-dev
  libgtest-dev cmake g++ make clang-format
  python3 python3-numpy python3-h5py python3-matplotlib
)
if [[ "${1:-}" == "--bench" ]]; then
  packages+=(openfoam openfoam-examples)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
else
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
"$here/build-hypre.sh"
echo "install-deps: done"
