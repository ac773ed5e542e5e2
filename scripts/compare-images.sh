#!/usr/bin/env bash
# Checks that every example scene renders byte-identically, by every method at a fixed seed, with
# this checkout's build and with a given commit's. Usage:
#   scripts/compare-images.sh COMMIT [BUILD_DIR]
# COMMIT is checked out in a temporary worktree and built there (Release, no tests or benchmarks);
# BUILD_DIR (default: build) holds this checkout's candela. Each scene is rendered small
# (CMP_RES, default 80x60, CMP_SPP samples, default 4) to linear EXR, and the files' pixels are
# compared bit for bit (cmp on the EXR files, whose headers hold no time stamp). CMP_OLD_BIN names
# a candela binary already built from COMMIT, to skip the build. Prints one line per (scene, method) and exits 1 if any differs.
set -euo pipefail
cd "$(dirname "$0")/.."
commit=${1:?usage: scripts/compare-images.sh COMMIT [BUILD_DIR]}
build=${2:-build}
res=${CMP_RES:-80x60}
spp=${CMP_SPP:-4}
methods=${CMP_METHODS:-"flat gouraud phong raycast whitted path radiosity"}
work=$(mktemp -d)
trap 'git worktree remove --force "$work/src" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
if [ -n "${CMP_OLD_BIN:-}" ]; then
  old=$CMP_OLD_BIN  # a candela binary built from COMMIT earlier
else
  git worktree add --detach "$work/src" "$commit" >/dev/null
  cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCANDELA_BUILD_TESTS=OFF \
        -DCANDELA_BUILD_BENCH=OFF >/dev/null
  cmake --build "$work/build" -j"$(nproc)" --target candela_cli >/dev/null
  old="$work/build/src/candela/app/candela"
fi
new="$build/src/candela/app/candela"
differ=0
for scene in scenes/*.json; do
  for m in $methods; do
    name=$(basename "$scene" .json)-$m
    a="$work/old-$name.exr"; b="$work/new-$name.exr"
    ra=0; rb=0
    "$old" render "$scene" -m "$m" --res "$res" --spp "$spp" --seed 7 -o "$a" >/dev/null \
       2>"$work/old.err" || ra=$?
    "$new" render "$scene" -m "$m" --res "$res" --spp "$spp" --seed 7 -o "$b" >/dev/null \
       2>"$work/new.err" || rb=$?
    if [ "$ra" -ne 0 ] || [ "$rb" -ne 0 ]; then
      if [ "$ra" -eq "$rb" ]; then echo "same-error $name (exit $ra)"; continue; fi
      echo "DIFFERS $name (exit $ra before, $rb now)"; differ=1; continue
    fi
    if cmp -s "$a" "$b"; then echo "identical $name"; else echo "DIFFERS $name"; differ=1; fi
  done
done
exit $differ
