#!/usr/bin/env bash
# Unpacks the importer test models of Debian's assimp-testmodels (another project's test suite:
# OBJ, OFF, PLY and STL files with UTF-16 text, Blender headers, degenerate facets, empty and
# malformed files ...) into DEST/models without installing the package or its dependencies.
# Usage: tests/fetch_assimp_models.sh DEST
set -euo pipefail
dest=${1:?usage: $0 DEST}
if [ -f "$dest/models/PLY/Wuson.ply" ]; then exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download assimp-testmodels >/dev/null 2>&1) || {
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && (cd "$work" && apt-get download assimp-testmodels); else
    echo "fetch_assimp_models: 'apt-get download assimp-testmodels' failed; run 'sudo apt-get update' first" >&2; exit 1; fi
}
dpkg -x "$work"/assimp-testmodels_*.deb "$work/pkg"
mkdir -p "$dest"
rm -rf "$dest/models"
cp -r "$work/pkg/usr/share/assimp/models" "$dest/models"
echo "fetch_assimp_models: $(find "$dest/models" -type f | wc -l) files in $dest/models"
