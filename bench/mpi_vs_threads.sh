#!/usr/bin/env bash
# Ranks against threads on one machine (docs/distributed.md, "Measured"): the same path-traced
# frame rendered by 2 MPI ranks × 1 thread and by 1 process × 2 threads, taking turns, so that
# the drift of a shared machine falls on both alike; the median wall time of each (process start,
# scene loading and writing included) and the efficiency of the ranks against the threads
# (threaded time ÷ ranked time; 1 = as fast). The two images are compared byte for byte.
#
#   bench/mpi_vs_threads.sh [ROUNDS] [CANDELA]
#     ROUNDS   runs of each (default 3)
#     CANDELA  the executable (default build/src/candela/app/candela)
#   MPI_BENCH_SCENE (scenes/cornell-mcguire.json), MPI_BENCH_RES (512x512), MPI_BENCH_SPP (256),
#   MPI_BENCH_RANKS (2): what is rendered, and by how many ranks (× 1 thread) against as many
#   threads.
#
#   bench/mpi_vs_threads.sh overheads [CANDELA]
#     each rank's seconds rendering and in MPI calls (--rank-times) at 4 and 8 ranks × 1 thread
#     (oversubscribed on a smaller machine), same frame.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
mode=compare
if [ "${1:-}" = overheads ]; then mode=overheads; shift; fi
rounds=3
if [ "$mode" = compare ] && [ $# -ge 1 ]; then rounds=$1; shift; fi
candela=${1:-$here/build/src/candela/app/candela}
[ -x "$candela" ] || { echo "mpi_vs_threads: $candela is not an executable" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "mpi_vs_threads: mpirun is missing (openmpi-bin)" >&2; exit 2; }
scene=${MPI_BENCH_SCENE:-$here/scenes/cornell-mcguire.json}
res=${MPI_BENCH_RES:-512x512}
spp=${MPI_BENCH_SPP:-256}
ranks=${MPI_BENCH_RANKS:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
render=(render "$scene" -m path --res "$res" --spp "$spp")

seconds() {  # seconds of wall time of the command
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f\n", b - a}'
}
median() { sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

if [ "$mode" = overheads ]; then
    for n in 4 8; do
        echo "$n ranks x 1 thread, $(basename "$scene") $res $spp spp:"
        mpirun --oversubscribe -np "$n" "$candela" "${render[@]}" --threads 1 --rank-times \
            -o "$out/o$n.exr" 2>&1 >/dev/null | grep 'rank .* of' | sort -t' ' -k3n
    done
    exit 0
fi

echo "$(basename "$scene"), path, $res, $spp spp; $rounds rounds of each, alternated"
: >"$out/threads" && : >"$out/ranks"
for ((r = 1; r <= rounds; ++r)); do
    t=$(seconds "$candela" "${render[@]}" --threads "$ranks" -o "$out/threads.exr")
    m=$(seconds mpirun --oversubscribe -np "$ranks" "$candela" "${render[@]}" --threads 1 \
        -o "$out/ranks.exr")
    echo "  round $r: 1 process x $ranks threads $t s, $ranks ranks x 1 thread $m s"
    echo "$t" >>"$out/threads"
    echo "$m" >>"$out/ranks"
done
cmp -s "$out/threads.exr" "$out/ranks.exr" && same=yes || same=NO
t=$(median <"$out/threads")
m=$(median <"$out/ranks")
printf 'median: threads %.2f s, ranks %.2f s; efficiency of the ranks %.1f %% (images identical: %s)\n' \
    "$t" "$m" "$(awk -v t="$t" -v m="$m" 'BEGIN {print 100 * t / m}')" "$same"
