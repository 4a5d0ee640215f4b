#!/bin/sh
# Unpacks (does not install) Debian's python3-paraview, of the same version as the installed
# paraview, into DEST. It holds ParaView's Python modules, which pvbatch needs, and the
# wrapping hierarchy files of ParaView's modules, which the plugin build needs. It cannot be
# installed: it conflicts with python3-vtk9 (both ship `vtkmodules`), which hybridvr needs.
# Does nothing when DEST already holds that version.
# Usage: unpack-python3-paraview.sh DEST
set -eu
dest=$1
version=$(dpkg-query -W -f='${Version}' paraview)
if [ -f "$dest/VERSION" ] && [ "$(cat "$dest/VERSION")" = "$version" ]; then
  exit 0
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"
(cd "$work" && apt-get download -q "python3-paraview=$version")
rm -rf "$dest"
mkdir -p "$dest"
dpkg -x "$work"/python3-paraview_*.deb "$dest"
echo "$version" > "$dest/VERSION"
