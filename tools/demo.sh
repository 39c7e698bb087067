#!/usr/bin/env bash
# The demo command: installs, builds, and shows the pipeline as far as it exists on two real meshes
# (cow and triceratops from Debian's libcgal-demo): validation, normalization and simplification,
# in the CLI and in headless Blender, which saves a .blend and renders a picture of it.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}
mkdir -p "$out"

./tools/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

for mesh in cow triceratops; do
  ./build/native/meshmorph info ".cache/meshes/$mesh.off"
  ./build/native/meshmorph simplify ".cache/meshes/$mesh.off" --vertices 500 --out "$out/${mesh}_500.obj"
done

blender -b --factory-startup --python-exit-code 1 --python tools/demo_scene.py -- \
  --meshes .cache/meshes/cow.off .cache/meshes/triceratops.off --out "$out"
echo "demo: wrote $out/demo.blend and $out/demo.png"
