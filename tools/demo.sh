#!/usr/bin/env bash
# The demo command: installs, builds, and morphs cow into triceratops (Debian's libcgal-demo meshes,
# the pairs of examples/cow_triceratops.json): on the CLI (info, param, morph with frames), then in
# headless Blender through the add-on itself (tools/demo_scene.py: import, scale to one size, UVs and
# painted textures, pairs on the source, meshmorph.bake with ARAP in-betweens and
# meshmorph.stage_previews), which saves a .blend with the baked morph and renders (EEVEE, Workbench
# for the maps) a contact sheet of the textured inputs, the common triangulation in both sphere maps and the baked result at
# t = 0, .25, .5, .75, 1.
#
# MESHMORPH_NO_BUILD=1 skips setup and build and uses what build/ and addon/meshmorph/ already hold.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}
mkdir -p "$out"

if [[ ${MESHMORPH_NO_BUILD:-0} != 1 ]]; then
  ./tools/setup.sh
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$(nproc)"
fi

for mesh in cow triceratops; do
  ./build/native/meshmorph info ".cache/meshes/$mesh.off"
  ./build/native/meshmorph param ".cache/meshes/$mesh.off" --out "$out/${mesh}_sphere.obj" --report "$out/${mesh}_sphere.json"
done

./build/native/meshmorph morph .cache/meshes/cow.off .cache/meshes/triceratops.off \
  --pairs examples/cow_triceratops.json --out "$out/morph" --frames 5

blender -b --factory-startup --python-exit-code 1 --python tools/demo_scene.py -- \
  --meshes .cache/meshes/cow.off .cache/meshes/triceratops.off --pairs examples/cow_triceratops.json --out "$out"
echo "demo: wrote $out/demo.blend and $out/demo.png"
