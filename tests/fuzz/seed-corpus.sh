#!/usr/bin/env bash
# Builds a fuzz target's seed corpus in DIR: the files of assets/ and scenes/ that the target's
# loader reads (at most 64 KiB each, so that every run starts fast), and tests/fuzz/seeds/TARGET/,
# small hand-made inputs for what those folders lack (JPEG, TGA, HDR and EXR variants, a glTF
# with its buffers and images as data: URIs, radiosity solutions, MERL headers).
#   tests/fuzz/seed-corpus.sh TARGET DIR
set -euo pipefail
target=$1
dir=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$dir"

# The files under assets/ and scenes/ with one of the extensions, up to 64 KiB.
sources() {
  local expr=() ext
  for ext in "$@"; do expr+=(-o -iname "*.$ext"); done
  find -L "$root/assets" "$root/scenes" -type f -size -65537c \( -false "${expr[@]}" \) | sort
}

add() {  # add NAME < bytes
  cat > "$dir/$1"
}

case "$target" in
  scene_json)
    for f in $(sources json); do add "$(basename "$f")" < "$f"; done ;;
  obj)
    # fuzz_obj.cpp: OBJ, then "\n#candela-fuzz-mtl\n" and the MTL its mtllib names.
    for f in $(sources obj); do
      mtl=$(sed -n 's/^mtllib[[:space:]]*//p' "$f" | head -n 1 | tr -d '\r')
      {
        sed 's/^mtllib .*/mtllib fuzz.mtl/' "$f"
        if [ -n "$mtl" ] && [ -f "$(dirname "$f")/$mtl" ]; then
          printf '\n#candela-fuzz-mtl\n'
          cat "$(dirname "$f")/$mtl"
        fi
      } | add "$(basename "$f")"
    done ;;
  gltf)
    for f in $(sources glb gltf); do add "$(basename "$f")" < "$f"; done ;;
  image)
    for f in $(sources png jpg jpeg tga hdr exr); do add "$(basename "$f")" < "$f"; done ;;
  pbrt)
    # fuzz_pbrt.cpp: the scene, then optionally "\n#candela-fuzz-ply\n" and a PLY (fuzz.ply).
    for f in $(sources pbrt); do add "$(basename "$f")" < "$f"; done ;;
  ply)
    for f in $(sources ply); do add "$(basename "$f")" < "$f"; done ;;
  mitsuba)
    # fuzz_mitsuba.cpp: the scene (its includes and meshes are not there: error paths).
    for f in $(sources xml); do add "$(basename "$f")" < "$f"; done ;;
  radiosity_solution | merl) ;;
  *)
    # A target with no case here yet starts from tests/fuzz/seeds/TARGET/ alone (or nothing).
    echo "seed-corpus.sh: no assets/ or scenes/ files listed for '$target'" >&2 ;;
esac
if [ -d "$root/tests/fuzz/seeds/$target" ]; then
  for f in "$root/tests/fuzz/seeds/$target"/*; do
    if [ -f "$f" ]; then add "seed-$(basename "$f")" < "$f"; fi
  done
fi
echo "seed-corpus.sh: $target: $(find "$dir" -type f | wc -l) inputs in $dir" >&2
