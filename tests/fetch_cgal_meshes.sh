#!/usr/bin/env bash
# Unpacks the real test meshes of Debian's libcgal-demo (data/meshes/*.off: homer, armadillo,
# bunny, elephant, meshes with holes, several components, degenerate faces ...) into
# DEST/data/meshes without installing the package or its Qt dependencies.
# Usage: tests/fetch_cgal_meshes.sh DEST
set -euo pipefail
dest=${1:?usage: $0 DEST}
if [ -f "$dest/data/meshes/homer.off" ]; then exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1) || {
  if [ "$(id -u)" = 0 ]; then apt-get update -qq && (cd "$work" && apt-get download libcgal-demo); else
    echo "fetch_cgal_meshes: 'apt-get download libcgal-demo' failed; run 'sudo apt-get update' first" >&2; exit 1; fi
}
dpkg -x "$work"/libcgal-demo_*.deb "$work/pkg"
mkdir -p "$dest"
tar -xzf "$work/pkg/usr/share/doc/libcgal-dev/data.tar.gz" -C "$dest" data/meshes
echo "fetch_cgal_meshes: $(ls "$dest/data/meshes" | wc -l) files in $dest/data/meshes"
