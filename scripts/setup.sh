#!/usr/bin/env bash
# Installs every Debian 12 package that Candela's build, tests and examples need.
# Idempotent and fast when everything is present: apt-get runs only for what is missing.
# Benchmark peers that are heavy (Embree, POV-Ray, Blender) live in bench/setup-peers.sh.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev
  nlohmann-json3-dev
  libtinyobjloader-dev
  libtinygltf-dev
  libpugixml-dev
  libstb-dev
  libjpeg62-turbo-dev
  libopenexr-dev
  libcli11-dev
  libosmesa6-dev
  libnanoflann-dev
  fonts-dejavu-core
  libsdl2-dev libimgui-dev
  xvfb xauth xdotool
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi

echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
