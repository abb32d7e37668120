#!/usr/bin/env bash
# Installs gouge's build and test dependencies from Debian's packages when they are missing.
# Usage: scripts/setup.sh [--bench] [--viewer]
#   --bench   also SciPy, for the continuum comparison of `gouge bench continuum`
#   --viewer  also ParaView (pvpython) and a virtual X server, to render trajectories headless
#             (scripts/render_trajectory.py; ~175 packages, ~450 MB)
set -euo pipefail
packages=(build-essential cmake pkg-config libsundials-dev libeigen3-dev libgsl-dev libhdf5-dev
  libgtest-dev libtomlplusplus-dev libcli11-dev libopenmpi-dev openmpi-bin python3-matplotlib python3-h5py python3-numpy clang-format
  clang libclang-rt-14-dev libomp-14-dev pybind11-dev python3-dev python3-pytest python3-nbconvert python3-ipykernel python3-mdanalysis lammps)
for flag in "$@"; do
  case "$flag" in
    --bench) packages+=(python3-scipy) ;;
    --viewer) packages+=(paraview python3-paraview xvfb xauth) ;;
    *) echo "setup: unknown option $flag (allowed: --bench, --viewer)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
