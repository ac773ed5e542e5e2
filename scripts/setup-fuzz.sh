#!/usr/bin/env bash
# Installs what the fuzz targets (tests/fuzz) and the sanitizer build need beyond scripts/setup.sh:
# clang and its compiler-rt (libFuzzer, ASan and UBSan runtimes for clang). Idempotent.
set -euo pipefail
bash "$(dirname "$0")/setup.sh"
packages=(clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
echo "setup-fuzz: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
