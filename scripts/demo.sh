#!/usr/bin/env bash
# Set up, build and render the default scene: the README's command (a). Prints the image's path.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target candela_cli >/dev/null
mkdir -p out
./build/src/candela/app/candela render scenes/default.json -o out/default.png
