#!/usr/bin/env bash
# The benchmark's own set-up (idempotent; run as root): Debian's python3-venv, then a virtual
# environment of its own with PyPI's vtk 9.7.2 wheel, the peer that Testing/Benchmark/peer_vtk.py
# runs in (PyPI's vtk has no SDK: it is a peer process, never a build dependency). The test
# command does not need any of this.
#   bash Utilities/setup_bench.sh [BUILD_DIR]     # venv in BUILD_DIR/bench-venv (default build/)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-${HYBRIDVR_BUILD_DIR:-$ROOT/build}}"
VENV="$BUILD/bench-venv"
PEER_VTK=9.7.2

if ! dpkg-query -W -f='${Status}' python3-venv 2>/dev/null | grep -q "install ok installed"; then
  echo "setup_bench: installing python3-venv"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends python3-venv
fi
have() {
  [ -x "$VENV/bin/python" ] && "$VENV/bin/python" -c \
    "import vtkmodules.vtkCommonCore as c, sys; sys.exit(c.vtkVersion.GetVTKVersion() != '$PEER_VTK')" 2>/dev/null
}
if have; then
  echo "setup_bench: vtk $PEER_VTK peer present in $VENV"
  exit 0
fi
echo "setup_bench: making $VENV with vtk==$PEER_VTK"
mkdir -p "$BUILD"
/usr/bin/python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q "vtk==$PEER_VTK"
have || { echo "setup_bench: vtk $PEER_VTK does not import in $VENV" >&2; exit 1; }
echo "setup_bench: vtk $PEER_VTK peer ready in $VENV"
