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
  libsuitesparse-dev
  libinih-dev libjansson-dev libcmocka-dev
  # triangle-mesh bodies (common/mesh_bridge.cpp): assimp reads STL/OBJ/PLY, CGAL (header-only)
  # answers distance and inside queries; optional in CMake (SUSP_WITH_MESH)
  libassimp-dev libcgal-dev
  python3-numpy python3-h5py python3-matplotlib python3-meshio
  # Trilinos 13.2 for the GMLS Stokes solver (gmls/trilinos_bridge.cpp). The -dev packages do
  # not depend on each other: the whole set is listed (DEPENDENCIES.md). Tpetra + Belos:
  libtrilinos-tpetra-dev libtrilinos-belos-dev libtrilinos-teuchos-dev libtrilinos-kokkos-dev
  libtrilinos-kokkos-kernels-dev libtrilinos-epetra-dev libtrilinos-epetraext-dev
  libtrilinos-triutils-dev libtrilinos-rtop-dev libtrilinos-thyra-dev libtrilinos-xpetra-dev
  libtrilinos-aztecoo-dev
  # Ifpack2, MueLu, Teko and what their CMake configs include (without the last ten,
  # find_package(Trilinos) fails: MueLuConfig/TekoConfig include Stratimikos, ML, Intrepid2...):
  libtrilinos-ifpack2-dev libtrilinos-muelu-dev libtrilinos-teko-dev libtrilinos-amesos2-dev
  libtrilinos-shylu-dev libtrilinos-trilinosss-dev libtrilinos-zoltan-dev libtrilinos-zoltan2-dev
  libtrilinos-amesos-dev libtrilinos-anasazi-dev libtrilinos-galeri-dev libtrilinos-ifpack-dev
  libtrilinos-intrepid2-dev libtrilinos-isorropia-dev libtrilinos-ml-dev libtrilinos-sacado-dev
  libtrilinos-shards-dev libtrilinos-stratimikos-dev
  # ... and for linking them (not pulled in even by trilinos-all-dev):
  libscotch-dev libptscotch-dev
)
# libFuzzer (scripts/fuzz.sh), only when the CI fuzzes (scripts/run-tests.sh, SUSP_CI_FUZZ=1)
if [ "${SUSP_CI_FUZZ:-0}" = 1 ]; then packages+=(clang-14 libclang-rt-14-dev); fi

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
