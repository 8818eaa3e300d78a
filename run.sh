#!/usr/bin/env bash
# ./run.sh — install what is missing, build Release into build/, and open the editor on the
# default scene: the armadillo raising an arm (a handle group rotated with ARAP, the feet a
# fixed group), or the bar demo session (an ARAP bend with its mean curvature) when
# libcgal-demo's meshes cannot be unpacked.
# With no display (DISPLAY and WAYLAND_DISPLAY unset) it replays the same session headlessly
# through the editor's code (EGL, no X needed) and says where the output went.
# Extra arguments go to the editor: ./run.sh path/to/mesh.off
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh
lapedit_install_dependencies
lapedit_build
bin=build/bin
demo=assets/sessions/demo.json
if tests/fetch_cgal_meshes.sh build/cgal-data && [[ -f build/cgal-data/data/meshes/armadillo.off ]]; then
    demo=assets/sessions/armadillo_arm.json
fi
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
    echo "lapedit: opening the editor (press H in the window for the controls)"
    if [[ $# -gt 0 ]]; then
        exec "$bin/lapedit" "$@"
    fi
    exec "$bin/lapedit" "$demo"
fi
out=out/demo
mkdir -p "$out"
echo "lapedit: no display, replaying $demo headlessly"
replay_args=()
# A folder an older lapedit wrote has no manifest of what replay owns: this script made it, so
# its files may be replaced once (replay itself refuses files it did not write).
if [[ -d "$out/session" && ! -f "$out/session/.lapedit-replay-manifest.json" ]]; then
    replay_args=(--overwrite)
fi
"$bin/lapedit" replay "$demo" --out "$out/session" "${replay_args[@]}"
echo
echo "lapedit demo: the replayed session is in $(pwd)/$out/session"
echo "  (final.off, field.txt, report.json with per-command timings, and the screenshots)"
ls "$out/session"
