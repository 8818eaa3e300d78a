#!/usr/bin/env bash
# ./run.sh — install what is missing, build Release into build/, and run lapedit's demo.
# Until the interactive editor lands, the demo runs headlessly: `lap -batch` reconstructs a bar
# from one anchor and bends it with two, then `lapedit replay` replays the demo session; it
# says where the output went.
set -euo pipefail
cd "$(dirname "$0")"
source third_party/bootstrap.sh
lapedit_install_dependencies
lapedit_build
out=out/demo
mkdir -p "$out"
bin=build/bin
# Bar vertex 0 sits at the bottom (z = 0) corner, the last vertex on the top (z = 4) face.
top=$(( $(sed -n 2p assets/meshes/bar.off | cut -d' ' -f1) - 1 ))
"$bin/lap" -batch -v -input_mesh assets/meshes/bar.off -output_mesh "$out/bar_translated.off" \
    -anchor 0 1 1 1
"$bin/lap" -batch -v -input_mesh assets/meshes/bar.off -output_mesh "$out/bar_bent.off" \
    -anchor 0 -0.5 -0.5 0 -anchor "$top" 1.5 0.5 3.5
# The demo session (assets/sessions/demo.json) replays headlessly through the editor's code.
"$bin/lapedit" replay assets/sessions/demo.json --out "$out/session"
echo
echo "lapedit demo: wrote $(pwd)/$out/bar_translated.off, $(pwd)/$out/bar_bent.off"
echo "              and the replayed session in $(pwd)/$out/session (final.off, field.txt, report.json)"
