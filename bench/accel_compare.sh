#!/usr/bin/env bash
# Alternated runs of one or more accel_bench binaries, each run with its own Embree figures:
# per binary, mesh, case and thread count, the median over the runs of the BVH ÷ Embree ratio
# (wall time, and CPU time in parentheses), its range, a 95 % bootstrap interval of that median
# and how many runs reached 1.0, and the median Mrays/s of both sides.
# The way to compare two builds of the BVH against Embree on a shared machine, whose speed drifts
# by several per cent from one quarter-hour to the next: the binaries take turns, so the drift
# falls on each alike, and each ratio is taken within one run.
#
#   bench/accel_compare.sh ROUNDS BIN [BIN ...] [-- ACCEL_BENCH_ARGS ...]
#     ROUNDS            runs of each binary (alternated: BIN1 BIN2 ... BIN1 BIN2 ...)
#     BIN               accel_bench executables (copy one aside before rebuilding to compare)
#     ACCEL_BENCH_ARGS  default: --structures bvh --repeat 5 --threads 1,2
#                       (e.g. -- --structures bvh --meshes bunny --cases shadow,incoherent)
#   ACCEL_COMPARE_KEEP=DIR  also keeps each run's JSON there (BIN-index-round.json), to pool sets
#
# Needs accel_bench built with Embree (bench/setup-peers.sh) and python3.
set -euo pipefail

usage() { echo "usage: accel_compare.sh ROUNDS BIN [BIN ...] [-- ACCEL_BENCH_ARGS ...]" >&2; exit 2; }
[ $# -ge 2 ] || usage
rounds=$1
shift
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || usage
bins=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
    [ -x "$1" ] || { echo "accel_compare: $1 is not an executable" >&2; exit 2; }
    bins+=("$1")
    shift
done
[ ${#bins[@]} -ge 1 ] || usage
args=(--structures bvh --repeat 5 --threads 1,2)
if [ $# -gt 0 ]; then
    shift
    [ $# -gt 0 ] && args=("$@")
fi
command -v python3 >/dev/null || { echo "accel_compare: python3 is missing (bench/setup-peers.sh)" >&2; exit 2; }

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((i = 1; i <= rounds; ++i)); do
    for ((b = 0; b < ${#bins[@]}; ++b)); do
        if ! "${bins[b]}" "${args[@]}" --json "$out/$b-$i.json" > "$out/$b-$i.log" 2>&1; then
            echo "accel_compare: ${bins[b]} failed (round $i):" >&2
            tail -5 "$out/$b-$i.log" >&2
            exit 1
        fi
    done
    echo "accel_compare: round $i of $rounds done" >&2
done

if [ -n "${ACCEL_COMPARE_KEEP:-}" ]; then
    mkdir -p "$ACCEL_COMPARE_KEEP"
    cp "$out"/*.json "$ACCEL_COMPARE_KEEP"/
fi

python3 - "$out" "$rounds" "${bins[@]}" <<'PY'
import json, random, statistics as st, sys
out, rounds, bins = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
rows = {}
for b, name in enumerate(bins):
    for i in range(1, rounds + 1):
        for r in json.load(open(f"{out}/{b}-{i}.json")):
            key = (r["mesh"], r["case"], r["threads"])
            rows.setdefault(key, {}).setdefault((b, r["structure"]), []).append(r)
if not any(s != "embree" for v in rows.values() for (_, s) in v):
    sys.exit("accel_compare: no Candela structure in the runs")
if not any(s == "embree" for v in rows.values() for (_, s) in v):
    sys.exit("accel_compare: no Embree figures (accel_bench built without Embree, or --no-embree)")
def median_ci(xs, resamples=4000):
    """95 % bootstrap percentile interval of the median (a fixed seed: the same runs give the
    same interval)."""
    rng = random.Random(1)
    meds = sorted(st.median(rng.choices(xs, k=len(xs))) for _ in range(resamples))
    return meds[int(0.025 * resamples)], meds[int(0.975 * resamples) - 1]

print(f"{rounds} alternated runs of each binary; BVH ÷ Embree per run, median (CPU-time median) "
      "[range] {95 % bootstrap interval of the median; runs at or above 1.0}; median Mrays/s, "
      "structure vs Embree")
for key in sorted(rows):
    print(f"{key[0]} {key[1]} {key[2]} thread(s)")
    for (b, s), recs in sorted(rows[key].items()):
        if s == "embree":
            continue
        wall = [r["ratio_to_embree"] for r in recs]
        cpu = [r["cpu_ratio_to_embree"] for r in recs]
        peer = [p["mrays_per_s"] for p in rows[key].get((b, "embree"), [])]
        mine = st.median(r["mrays_per_s"] for r in recs)
        peer_s = f"{st.median(peer):.2f}" if peer else "-"
        lo, hi = median_ci(wall)
        above = sum(w >= 1.0 for w in wall)
        print(f"  {bins[b]} {s}: {st.median(wall):.3f} ({st.median(cpu):.3f}) "
              f"[{min(wall):.2f}–{max(wall):.2f}] {{{lo:.3f}–{hi:.3f}; {above}/{len(wall)}}}  "
              f"{mine:.2f} vs {peer_s}")
PY
