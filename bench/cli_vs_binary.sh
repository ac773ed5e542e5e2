#!/usr/bin/env bash
# Times this checkout's `candela render` against another build's (an older commit's binary) on the
# same scenes and methods, alternating the two ROUNDS times so that the machine's drift falls on
# both, and prints per case the median wall time of each and the median of the per-round ratios
# (new ÷ old; < 1: this build is faster). Usage:
#   bench/cli_vs_binary.sh OLD_CANDELA [ROUNDS] [BUILD_DIR]
# Cases (scene, method, resolution, spp) are the CASES variable's lines, "scene method WxH spp";
# the default is the path tracer, Whitted and ray casting on the Cornell box and the bunny.
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: bench/cli_vs_binary.sh OLD_CANDELA [ROUNDS] [BUILD_DIR]}
rounds=${2:-5}
new=${3:-build}/src/candela/app/candela
cases=${CASES:-"scenes/cornell-box.json path 320x240 64
scenes/cornell-whitted.json whitted 640x480 4
scenes/bunny.json raycast 1280x960 1
scenes/bunny-glass.json whitted 640x480 1"}
threads=${THREADS:-0}
python3 - "$old" "$new" "$rounds" "$threads" "$cases" <<'PY'
import statistics, subprocess, sys, tempfile, time, os
old, new, rounds, threads, cases = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
out = tempfile.mkdtemp()
def run(binary, scene, method, res, spp):
    cmd = [binary, "render", scene, "-m", method, "--res", res, "--spp", spp, "-o",
           os.path.join(out, "x.exr")]
    if threads != "0": cmd += ["--threads", threads]
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t
print(f"{'case':48s} {'old s':>8s} {'new s':>8s} {'new/old':>8s}  (medians of {rounds} alternated rounds)")
for line in cases.strip().splitlines():
    scene, method, res, spp = line.split()
    run(new, scene, method, res, spp)  # warm the file cache
    o, n, r = [], [], []
    for k in range(rounds):
        if k % 2 == 0:
            a = run(old, scene, method, res, spp); b = run(new, scene, method, res, spp)
        else:
            b = run(new, scene, method, res, spp); a = run(old, scene, method, res, spp)
        o.append(a); n.append(b); r.append(b / a)
    name = f"{os.path.basename(scene)} {method} {res} {spp}spp"
    print(f"{name:48s} {statistics.median(o):8.3f} {statistics.median(n):8.3f} "
          f"{statistics.median(r):8.3f}  (ratios {min(r):.3f}–{max(r):.3f})")
PY
