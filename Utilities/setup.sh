#!/usr/bin/env bash
# Installs exactly what hybridvr needs from Debian 12's packages (idempotent; run as root).
set -euo pipefail
PKGS=(
  cmake ninja-build g++ pkg-config
  libvtk9-dev python3-vtk9          # VTK 9.1 with its Python wrapping (vtkWrapPython-9.1)
  libopenimageio-dev python3-openimageio openimageio-tools
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri   # EGL + Mesa's llvmpipe
  xvfb xauth                        # GLX backend tests start their own Xvfb
  nlohmann-json3-dev                # scene-file parsing
  python3-numpy python3-pytest python3-matplotlib
  libvolpack1-dev mricron-data      # real volumes (brainsmall, Colin27)
  paraview paraview-dev openmpi-bin # the ParaView plugin and its distributed test; never with
                                    # recommends: they pull python3-paraview, which removes
                                    # python3-vtk9 (the build unpacks it privately instead)
  python3-pip
  clang-14 libclang-rt-14-dev       # libFuzzer: the suite's short fuzz run (Testing/Fuzz)
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
