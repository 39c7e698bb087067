#!/usr/bin/env bash
# The demo command: installs, builds, and shows the pipeline as far as it exists on two real meshes
# (cow and triceratops from Debian's libcgal-demo): validation, simplification and sphere maps on the
# CLI, then in headless Blender the inputs, their simplified versions, their sphere maps and the maps
# after aligning the shipped feature pairs, saved as a .blend and rendered to a picture.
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
  ./build/native/meshmorph param ".cache/meshes/$mesh.off" --out "$out/${mesh}_sphere.obj" --report "$out/${mesh}_sphere.json"
done

blender -b --factory-startup --python-exit-code 1 --python tools/demo_scene.py -- \
  --meshes .cache/meshes/cow.off .cache/meshes/triceratops.off --pairs examples/cow_triceratops.json --out "$out"
echo "demo: wrote $out/demo.blend and $out/demo.png"
