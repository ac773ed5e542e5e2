#!/usr/bin/env bash
# SPPM against Candela's path tracer at equal time on the glass-sphere Cornell box
# (scenes/cornell-glass-sphere.json, 512²): a long path-traced reference (REF_TIME s, default
# 600), then the path tracer and SPPM each for TIME s (default 60, the issue's figure), both with
# --time-limit, and their relMSE against the reference over the whole image and over the caustic
# (REGION="X0 Y0 X1 Y1", pixels, row 0 at the top; default 220 440 390 480: the floor around the
# sphere's contact point — its shadow and the caustic in it — and the sphere's foot). exr_relmse's `spp` is the samples (path) or passes (SPPM) each render reached.
# A render with --time-limit stops after the pass that crosses it, and passes double (1, 1, 2,
# 4, … samples), so each takes between TIME and about 2·TIME: the script prints the wall and CPU
# (user) times and compares at equal time by scaling the path tracer's relMSE by its CPU time over
# SPPM's (the path tracer is unbiased, so its relMSE falls as 1/time; SPPM's relMSE is taken as
# measured). CPU time, not wall time, is what a machine shared with other work gives each alike.
# The ratio path ÷ SPPM of the caustic's relMSE at equal time is the issue's target (≥ 4).
# KEEP=DIR keeps the EXRs there (and reuses a reference.exr found there). Needs the build: cmake --build build --target candela_cli exr_relmse.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD:-$root/build}"
candela="$build/src/candela/app/candela"
relmse="$build/bench/exr_relmse"
for exe in "$candela" "$relmse"; do
  [[ -x "$exe" ]] || { echo "sppm_vs_path.sh: $exe is missing; build it first" >&2; exit 2; }
done
scene="$root/scenes/cornell-glass-sphere.json"
time_s="${TIME:-60}"
ref_time="${REF_TIME:-600}"
region="${REGION:-220 440 390 480}"
keep="${KEEP:-}"
dir="${keep:-$(mktemp -d)}"
mkdir -p "$dir"
[[ -n "$keep" ]] || trap 'rm -rf "$dir"' EXIT

render() {  # name method seconds [args...]
  local name="$1" method="$2" seconds="$3"
  shift 3
  /usr/bin/time -f "%e %U" -o "$dir/$name.time" "$candela" render "$scene" -m "$method" \
    --res 512x512 --spp 1048576 --time-limit "$seconds" --seed "${SEED:-1}" "$@" \
    -o "$dir/$name.exr" > /dev/null 2> "$dir/$name.log"
}
if [[ ! -f "$dir/reference.exr" ]]; then
  SEED=7 render reference path "$ref_time"
fi
render path path "$time_s"
render sppm sppm "$time_s"
echo "scene $scene, 512x512, $(nproc) cores shared with other work (load $(cut -d' ' -f1-3 /proc/loadavg))"
for name in reference path sppm; do
  read -r wall user < "$dir/$name.time"
  echo "$name: wall ${wall} s, user ${user} s"
done
# shellcheck disable=SC2086
"$relmse" "$dir/reference.exr" $region "$dir/path.exr" "$dir/sppm.exr" | tee "$dir/relmse.txt"
read -r _ path_cpu < "$dir/path.time"
read -r _ sppm_cpu < "$dir/sppm.time"
awk -v tp="$path_cpu" -v ts="$sppm_cpu" '
  $1 ~ /path.exr$/ { p = $5; pi = $3 } $1 ~ /sppm.exr$/ { s = $5; si = $3 }
  END {
    printf "relMSE path / sppm as measured (%.1f s against %.1f s of CPU): caustic %.2f, image %.2f\n", tp, ts, p / s, pi / si
    printf "relMSE path / sppm at equal CPU time (path scaled to %.1f s): caustic %.2f, image %.2f\n", ts, p * tp / ts / s, pi * tp / ts / si
  }' "$dir/relmse.txt"
