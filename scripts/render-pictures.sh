#!/usr/bin/env bash
# Renders every example scene with every local method into docs/images/ (the README's pictures).
# Usage: scripts/render-pictures.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
candela=${1:-build}/src/candela/app/candela
mkdir -p docs/images
for scene in scenes/*.json; do
  name=$(basename "$scene" .json)
  for method in flat gouraud phong; do
    "$candela" render "$scene" -m "$method" -o "docs/images/$name-$method.png" >/dev/null
  done
done
ls docs/images
