#!/usr/bin/env bash
# Install every Debian 12 package susp needs (idempotent; quiet on success).
# Run as root (or with sudo). Trilinos packages come with the GMLS Stokes solver.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git clang-format
  libopenmpi-dev openmpi-bin
  libfftw3-dev libfftw3-mpi-dev
  libhdf5-openmpi-dev
  liblapacke-dev libopenblas-dev
  libinih-dev libjansson-dev libcmocka-dev
  python3-numpy python3-h5py python3-matplotlib python3-meshio
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO=sudo; else
    echo "setup-deps: need root to install: ${missing[*]}" >&2; exit 1; fi
else SUDO=; fi
log=$(mktemp)
export DEBIAN_FRONTEND=noninteractive
if ! { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  cat "$log" >&2
  echo "setup-deps: installing ${missing[*]} failed" >&2
  exit 1
fi
rm -f "$log"
