#!/usr/bin/env bash
# The MPI tests of docs/distributed.md, run by ctest when Candela is built with MPI:
#   mpi_test.sh MPIEXEC CANDELA SOURCE_DIR WORK_DIR CASE [ARGS...]
# CASE identical SCENE METHOD [RENDER ARGS...]: one-process `candela render` against
#   `mpirun -np 1, 2, 3, 4`, the files compared byte for byte (cmp).
# CASE orbit: an --orbit turntable, frame files compared byte for byte.
# CASE time-limit: --time-limit crossed by the first pass stops every rank after it.
# CASE sigterm: SIGTERM to mpirun writes the finished passes of every rank, equal to a
#   one-process render of that many samples.
# CASE dead-rank: a rank killed by SIGKILL ends the job with status != 0, the old image intact.
# CASE bad-input: an error on the ranks ends the job with status != 0 and the error's text.
set -u
mpiexec=$1 candela=$2 src=$3 work=$4 case=$5
shift 5
# CI runs as root; more ranks than cores; shared memory without ptrace (containers).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1
# In the sanitizer build (scripts/test-asan.sh) the ranks run with ASan and UBSan but without
# LeakSanitizer: Open MPI's start-up allocations in its plug-ins (mca_*.so) outlive the ranks, and
# their one-frame stacks name "<unknown module>", which no suppression can match (tried with
# OMPI_MCA_mca_base_component_disable_dlclose=1: the same). Every other test of the same render
# code (one process, no MPI) keeps leak checking.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
on_ranks() { "$mpiexec" --oversubscribe -np "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
dir="$work/mpi-$case-$$"
rm -rf "$dir" && mkdir -p "$dir" || exit 1
trap '[ -n "${MPI_TEST_KEEP:-}" ] || rm -rf "$dir"' EXIT
scenes="$src/scenes"
small=(--res 64x48 --spp 4 --threads 1)

case "$case" in
identical)
    scene=$1 method=$2
    shift 2
    "$candela" render "$scenes/$scene" -m "$method" "${small[@]}" "$@" -o "$dir/one.exr" \
        >/dev/null || fail "one process: candela render exited $?"
    for n in 1 2 3 4; do
        on_ranks "$n" "$candela" render "$scenes/$scene" -m "$method" "${small[@]}" "$@" \
            -o "$dir/ranks$n.exr" >/dev/null || fail "mpirun -np $n exited $?"
        cmp "$dir/one.exr" "$dir/ranks$n.exr" || fail "$method on $n ranks differs from one process"
        echo "$scene by $method: $n ranks = one process, byte for byte"
    done
    ;;
orbit)
    "$candela" render "$scenes/cornell-box.json" -m path "${small[@]}" --orbit 5 \
        -o "$dir/one.png" >/dev/null || fail "one process: exited $?"
    for n in 2 3; do
        on_ranks "$n" "$candela" render "$scenes/cornell-box.json" -m path "${small[@]}" --orbit 5 \
            -o "$dir/r$n.png" >"$dir/list$n.txt" || fail "mpirun -np $n exited $?"
        [ "$(wc -l <"$dir/list$n.txt")" = 5 ] || fail "$n ranks listed $(cat "$dir/list$n.txt")"
        for i in 0000 0001 0002 0003 0004; do
            cmp "$dir/one-$i.png" "$dir/r$n-$i.png" || fail "frame $i on $n ranks differs"
        done
        echo "--orbit 5 on $n ranks: every frame = one process"
    done
    ;;
time-limit)
    # The first pass (1 spp) crosses the limit: every rank stops after it, as one process does.
    "$candela" render "$scenes/cornell-box.json" -m path --res 64x48 --spp 1 --threads 1 \
        -o "$dir/one.exr" >/dev/null || fail "one process: exited $?"
    on_ranks 3 "$candela" render "$scenes/cornell-box.json" -m path --res 64x48 --spp 1024 \
        --threads 1 --time-limit 0.000001 -o "$dir/ranks.exr" >/dev/null || fail "mpirun exited $?"
    cmp "$dir/one.exr" "$dir/ranks.exr" || fail "3 ranks with --time-limit: not the 1-spp image"
    echo "--time-limit on 3 ranks: stopped after the first pass on every rank"
    ;;
sigterm)
    # "$mpiexec" itself, not the function: $! must be mpirun's pid, not a subshell's.
    "$mpiexec" --oversubscribe -np 2 "$candela" render "$scenes/cornell-box.json" -m path \
        --res 96x96 --spp 100000 --threads 1 -o "$dir/ranks.exr" >/dev/null 2>"$dir/err.txt" &
    pid=$!
    sleep 3
    kill -TERM "$pid"
    wait "$pid"
    status=$?
    [ "$status" != 0 ] || fail "mpirun exited 0 after SIGTERM"
    spp=$(sed -n 's/.*stopped by SIG[A-Z]* after \([0-9]*\) of.*/\1/p' "$dir/err.txt")
    [ -n "$spp" ] && [ "$spp" -ge 1 ] || fail "no 'stopped ... after N of' line: $(cat "$dir/err.txt")"
    "$candela" render "$scenes/cornell-box.json" -m path --res 96x96 --spp "$spp" --threads 1 \
        -o "$dir/one.exr" >/dev/null || fail "one process: exited $?"
    cmp "$dir/one.exr" "$dir/ranks.exr" || fail "the stopped image is not the $spp-spp image"
    echo "SIGTERM to mpirun (status $status): wrote the $spp spp both ranks finished"
    ;;
dead-rank)
    "$candela" render "$scenes/cornell-box.json" -m path "${small[@]}" -o "$dir/image.exr" \
        >/dev/null || fail "one process: exited $?"
    cp "$dir/image.exr" "$dir/good.exr"
    # Rank 1 is killed two seconds in; the exec keeps its pid for the kill.
    on_ranks 2 sh -c 'if [ "$OMPI_COMM_WORLD_RANK" = 1 ]; then (sleep 2; kill -9 $$) & fi
                    exec "$0" "$@"' \
        "$candela" render "$scenes/cornell-box.json" -m path --res 96x96 --spp 100000 \
        --threads 1 -o "$dir/image.exr" >/dev/null 2>"$dir/err.txt"
    status=$?
    [ "$status" != 0 ] || fail "mpirun exited 0 with a killed rank"
    cmp "$dir/good.exr" "$dir/image.exr" || fail "the old image was replaced"
    ls "$dir" | grep -q 'partial' && fail "a temporary file was left: $(ls "$dir")"
    echo "a killed rank: mpirun exited $status, the old image intact"
    ;;
bad-input)
    on_ranks 2 "$candela" render "$dir/missing.json" -o "$dir/x.png" >/dev/null 2>"$dir/err.txt"
    status=$?
    [ "$status" != 0 ] || fail "mpirun exited 0 for a missing scene"
    grep -q "scene file not found" "$dir/err.txt" || fail "no error text: $(cat "$dir/err.txt")"
    [ -e "$dir/x.png" ] && fail "an image was written"
    echo "a missing scene on 2 ranks: status $status, the error named"
    ;;
*)
    fail "unknown case $case"
    ;;
esac
