#!/usr/bin/env bash
# Installs etalon's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped; apt is asked only when something is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git python3
  libopencv-dev          # correlation, filtering, image pyramids
  libopenimageio-dev     # every image format but PNG/JPEG (loaded lazily: libetalon_oiio.so)
  libpng-dev             # PNG read/write (the photos, overlays, id masks)
  libjpeg-dev            # JPEG read/write (libjpeg-turbo)
  openimageio-tools
  libeigen3-dev          # small dense linear algebra (fits, PSF inversion)
  libglm-dev             # vector math in the renderer
  libgtest-dev libgmock-dev
  libbenchmark-dev       # micro-benchmarks
  nlohmann-json3-dev     # JSON model/scene/conditions files
  libcli11-dev           # command line
  libtbb-dev             # work-stealing parallel loops
  libfmt-dev             # formatting of messages and reports
  clang-format           # the format check of CI (scripts/check_format.sh)
  povray                 # independent CSG tracer for the cross-check tests
  blender                # Cycles path tracer: the second independent photo source (etalon synth --cycles)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
