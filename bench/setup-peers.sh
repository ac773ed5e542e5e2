#!/usr/bin/env bash
# Installs the heavy benchmark peers that scripts/setup.sh leaves out (Debian 12 packages):
#   libembree-dev  Embree 3 — the rays/s peer for accel/ (and Candela's optional Embree backend)
#   povray         POV-Ray 3.7 — the Whitted ray-tracing and photon-mapping time peer
#   blender        Blender 3.4 (Cycles) — the path-tracing time/error peer
#   valgrind       callgrind, for bench/accel_instructions.sh (instructions per ray, BVH and Embree)
#   python3        bench/accel_compare.sh's summary of alternated runs
# Mesa (libosmesa6-dev), the rasterizer peer, is a test dependency and comes with scripts/setup.sh.
# Idempotent: apt-get runs only for what is missing. Several hundred MB; not run by the build.
set -euo pipefail

packages=(
  libembree-dev
  povray
  blender
  valgrind
  python3
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-peers: every peer is installed" >&2
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi

echo "setup-peers: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
