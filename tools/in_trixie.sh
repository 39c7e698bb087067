#!/usr/bin/env bash
# Runs one command inside the Debian trixie folder made by tools/trixie.sh (Blender 4.3, Python 3.13).
#
#   tools/in_trixie.sh [--bind HOST_DIR:CHROOT_DIR]... [--own-network] [--] COMMAND [ARG...]
#
# --own-network: the command also gets a network namespace of its own (no network, only a loopback
# that is down). The GUI tests run xvfb-run there: an X server listens on an abstract unix socket
# (@/tmp/.X11-unix/X<n>), which a private /tmp does not hide, so without it Xvfb :99 in the folder
# would collide with one of the host's (or of another test), and Blender there could reach the wrong one.
#
# The command runs in a mount namespace of its own (unshare --mount): /proc, /dev, /dev/shm, /sys, a
# private /tmp (also HOME) and the source tree at /meshmorph are mounted there and vanish with the
# command, so nothing is left mounted if it crashes, and any number of commands can run at once (ctest
# -j) without counting mounts. The environment is a clean one: PATH, HOME, LANG, plus the caller's
# MESHMORPH_* and BLENDER_* variables. Needs root (chroot, mount).
set -euo pipefail

source_dir=$(cd "$(dirname "$0")/.." && pwd)
root=${MESHMORPH_TRIXIE_ROOT:-/var/cache/meshmorph/trixie}

binds=("$source_dir:/meshmorph")
namespaces=(--mount)
while (($#)); do
  case $1 in
    --bind) binds+=("$2"); shift 2 ;;
    --own-network) namespaces+=(--net); shift ;;
    --) shift; break ;;
    *) break ;;
  esac
done
(($#)) || { echo "usage: $0 [--bind HOST:CHROOT]... [--own-network] COMMAND [ARG...]" >&2; exit 2; }
[[ -f $root/.meshmorph-base ]] || { echo "in_trixie: no trixie folder at $root; run tools/trixie.sh" >&2; exit 1; }
[[ $(id -u) -eq 0 ]] || { echo "in_trixie: needs root (chroot and mount)" >&2; exit 1; }

# The clean environment for the chroot, as NAME=VALUE words for env -i.
environment=(PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin HOME=/tmp LANG=C.UTF-8)
while IFS= read -r -d '' entry; do
  case $entry in MESHMORPH_*=* | BLENDER_*=*) environment+=("$entry") ;; esac
done < <(env -0)

# Everything below runs in the new mount namespace; its mounts are private (not propagated back), and
# the command is killed if unshare is (a ctest time-out).
exec unshare "${namespaces[@]}" --propagation private --fork --kill-child -- /bin/bash -euo pipefail -c '
  root=$1; shift
  nbinds=$1; shift
  for ((i = 0; i < nbinds; i++)); do
    host=${1%%:*}; inside=${1#*:}; shift
    mkdir -p "$root$inside"
    mount --bind "$host" "$root$inside"
  done
  nenv=$1; shift
  environment=("${@:1:nenv}"); shift "$nenv"
  mount -t proc proc "$root/proc"
  mount --rbind /dev "$root/dev"
  mount -t tmpfs -o mode=1777 shm "$root/dev/shm"
  mount --rbind /sys "$root/sys"
  mount -t tmpfs -o mode=1777 tmp "$root/tmp"
  exec chroot "$root" /usr/bin/env -i "${environment[@]}" "$@"
' in_trixie "$root" "${#binds[@]}" "${binds[@]}" "${#environment[@]}" "${environment[@]}" "$@"
