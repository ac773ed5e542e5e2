#!/usr/bin/env bash
# Radiosity scaling on the Cornell box: progressive refinement (hemicube) against hierarchical
# radiosity at ~1k, 10k and 100k elements (element sizes 0.25, 0.05, 0.016), on THREADS threads
# (default 2). Writes OUT/radiosity-scaling.md (the markdown table) and
# OUT/radiosity-scaling.png (the log-log plot, drawn by radiosity_plot: no plotting package),
# OUT defaulting to docs/images. Needs the build: cmake --build build --target radiosity_bench
# radiosity_plot (BUILD=dir to use another).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD:-$root/build}"
out="${OUT:-$root/docs/images}"
threads="${THREADS:-2}"
sizes="${SIZES:-0.25,0.05,0.016}"
mkdir -p "$out"
for exe in radiosity_bench radiosity_plot; do
  if [[ ! -x "$build/bench/$exe" ]]; then
    echo "radiosity_scaling.sh: $build/bench/$exe is missing; build it with" >&2
    echo "  cmake --build $build --target radiosity_bench radiosity_plot" >&2
    exit 2
  fi
done
csv="$(mktemp)"
trap 'rm -f "$csv"' EXIT
{
  echo "Cornell box (scenes/cornell-box.json), $threads threads, $(nproc) cores, $(date -u +%Y-%m-%d)."
  echo "Converged: unshot (progressive) or change (hierarchical) power < 0.1 % of the emitted."
  echo
  "$build/bench/radiosity_bench" --sizes "$sizes" --threads "$threads" --csv "$csv"
} > "$out/radiosity-scaling.md.partial"
mv "$out/radiosity-scaling.md.partial" "$out/radiosity-scaling.md"
"$build/bench/radiosity_plot" "$csv" "$out/radiosity-scaling.png"
cat "$out/radiosity-scaling.md"
echo "$out/radiosity-scaling.png"
