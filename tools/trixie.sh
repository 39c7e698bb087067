#!/usr/bin/env bash
# Blender 4.3 for the tests: a Debian trixie folder (debootstrap) with Blender and the build tools, and
# the meshmorph module built there for trixie's Python 3.13 into addon/meshmorph/, beside the module
# for bookworm's Python 3.11 (each Python loads the one of its own ABI tag).
#
#   tools/trixie.sh            make or check the folder, then build the module
#   tools/trixie.sh --module   only build the module (the folder must be ready; the build's
#                              meshmorph_module_trixie target runs this)
#
# Idempotent and cached outside the clone (MESHMORPH_TRIXIE_ROOT, default /var/cache/meshmorph/trixie):
# the first run debootstraps and installs (minutes), later runs only check the packages and rebuild
# the module, which ccache in the folder makes quick even from a fresh clone. Needs root; runs of it
# for any clone take turns (a lock beside the folder).
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=$PWD
root=${MESHMORPH_TRIXIE_ROOT:-/var/cache/meshmorph/trixie}
module_only=false
[[ ${1:-} == --module ]] && module_only=true

packages=(
  blender python3-dev python3-numpy
  g++ cmake make ccache
  libeigen3-dev libopenmesh-dev nlohmann-json3-dev pybind11-dev libcgal-dev libgmp-dev libmpfr-dev
  # The GUI tests in a window: a virtual X server (xvfb-run needs xauth, and mcookie, which trixie has
  # in util-linux-extra), XTest for blender_tests/xinput.py, Mesa's software OpenGL (llvmpipe).
  xvfb xauth util-linux-extra libxtst6 libx11-6 libgl1 libglx-mesa0 libegl1 libegl-mesa0 libgl1-mesa-dri
)

log() { echo "trixie: $*"; }
[[ $(id -u) -eq 0 ]] || { echo "trixie: needs root (debootstrap, chroot)" >&2; exit 1; }
mkdir -p "$(dirname "$root")"
exec 9>"$root.lock"
flock 9

if ! $module_only; then
  # The mirror: the one this machine's apt uses for Debian (deb.debian.org unless told otherwise).
  mirror=${MESHMORPH_TRIXIE_MIRROR:-}
  if [[ -z $mirror ]]; then
    mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources \
      2>/dev/null | grep -v '^[[:space:]]*#' | grep -oE 'https?://[^ ]*/debian/?( |$)' | head -n1 | tr -d ' ' || true)
    mirror=${mirror:-http://deb.debian.org/debian}
  fi

  if ! command -v debootstrap >/dev/null || [[ ! -f /usr/share/debootstrap/scripts/trixie ]]; then
    log "installing debootstrap"
    apt-get update -q
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q debootstrap
  fi

  # 1. The base system, made in a side folder and moved into place only when complete.
  if [[ ! -f $root/.meshmorph-base ]]; then
    log "debootstrap trixie (minbase) from $mirror into $root"
    rm -rf "$root.partial"
    debootstrap --variant=minbase trixie "$root.partial" "$mirror"
    touch "$root.partial/.meshmorph-base"
    rm -rf "$root" && mv "$root.partial" "$root"
  fi
  [[ -e $root/etc/mtab || -L $root/etc/mtab ]] || ln -s ../proc/self/mounts "$root/etc/mtab"  # Blender reads it

  # 2. The packages (only the missing ones; none on a cached rerun). No daemons start in the folder.
  missing=()
  for p in "${packages[@]}"; do
    chroot "$root" dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    log "installing ${missing[*]}"
    rm -f "$root/.meshmorph-ready"
    printf '#!/bin/sh\nexit 101\n' > "$root/usr/sbin/policy-rc.d" && chmod +x "$root/usr/sbin/policy-rc.d"
    tools/in_trixie.sh /bin/sh -c "apt-get update -q && DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -q --no-install-recommends ${missing[*]} && apt-get clean"
  fi
elif [[ ! -f $root/.meshmorph-ready ]]; then
  echo "trixie: $root is not ready; run tools/trixie.sh" >&2
  exit 1
fi

# 3. The module for Python 3.13, built in the folder from the source tree mounted at /meshmorph: only
# the module, no tests or benchmarks; one build folder there per clone (named after its path).
build=/var/build/$(echo "$source_dir" | tr -c 'A-Za-z0-9\n' '_')
log "building _meshmorph in $root$build"
tools/in_trixie.sh /bin/sh -ec "
  export CCACHE_DIR=/var/cache/ccache
  cmake -S /meshmorph -B $build -DCMAKE_BUILD_TYPE=Release \
    -DMESHMORPH_TESTS=OFF -DMESHMORPH_BENCH=OFF -DMESHMORPH_PYTHON=ON \
    -DPython_EXECUTABLE=/usr/bin/python3 -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
  cmake --build $build --target _meshmorph -j\$(nproc)"
$module_only && exit 0

tools/in_trixie.sh /usr/bin/python3 -c "
import sys; sys.path.insert(0, '/meshmorph/addon')
from meshmorph import _meshmorph
print('trixie: Python', sys.version.split()[0], 'loads', _meshmorph.__file__)"
touch "$root/.meshmorph-ready"  # what tests/blender43.cmake looks for
log "ready: $(tools/in_trixie.sh blender --version 2>/dev/null | head -n1) in $root (${SECONDS} s)"
