#!/usr/bin/env bash
# Installs what meshmorph needs on Debian bookworm and lays out the real test meshes.
# Idempotent: a second run installs nothing and copies nothing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ cmake make
  libeigen3-dev libopenmesh-dev nlohmann-json3-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  googletest libgtest-dev libbenchmark-dev
  blender libcgal-demo libcgal-dev libgmp-dev libmpfr-dev
  xvfb xauth libxtst6
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q "${missing[@]}"
fi

# The real meshes: Debian's libcgal-demo ships them inside a tarball.
data_tar=/usr/share/doc/libcgal-dev/data.tar.gz
mesh_dir=.cache/meshes
if [[ ! -f $mesh_dir/.complete ]]; then
  [[ -f $data_tar ]] || { echo "setup: $data_tar is missing (package libcgal-demo)" >&2; exit 1; }
  rm -rf "$mesh_dir" && mkdir -p "$mesh_dir"
  tar -xzf "$data_tar" -C "$mesh_dir" --strip-components=2 --wildcards 'data/meshes/*.off'
  touch "$mesh_dir/.complete"
fi
echo "setup: ready ($(ls "$mesh_dir"/*.off | wc -l) meshes in $mesh_dir)"
