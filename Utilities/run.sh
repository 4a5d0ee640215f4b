#!/usr/bin/env bash
# hybridvr's entry point. On a fresh Debian 12 machine, as root:
#   bash Utilities/run.sh demo    # install, build, render the demo volume headless, print statistics
#   bash Utilities/run.sh test    # install, build, run the whole test suite (ctest)
#   bash Utilities/run.sh build   # install and build only
#   bash Utilities/run.sh bench   # install, build, set up the vtk 9.7.2 peer, run the benchmark
#                                 # (under an hour; bench --quick: a few minutes)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${HYBRIDVR_BUILD_DIR:-$ROOT/build}"
JOBS="${HYBRIDVR_JOBS:-$(nproc)}"
cmd="${1:-demo}"

bash "$ROOT/Utilities/setup.sh"
/usr/bin/python3 "$ROOT/Utilities/prepare_data.py" "$ROOT/data" || echo "run.sh: some volumes could not be prepared (tests that need them will say so)"
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$BUILD" -j "$JOBS"

case "$cmd" in
  build) ;;
  demo)
    out="$BUILD/demo"
    mkdir -p "$out"
    "$BUILD/bin/hybridvr" render "$ROOT/Examples/Scenes/demo_head.json" \
      --output "$out/demo_head.png" --stats "$out/demo_head_stats.json"
    # The PNG's alpha is the accumulated opacity; the preview drops it (RGB already holds the
    # volume over the background) so that any viewer shows the picture of the README.
    oiiotool --iconfig oiio:UnassociatedAlpha 1 "$out/demo_head.png" --ch R,G,B -o "$out/demo_head_preview.png"
    echo "demo image: $out/demo_head.png (RGBA; opaque preview: $out/demo_head_preview.png)"
    cat "$out/demo_head_stats.json"; echo
    ;;
  test)
    cd "$BUILD"
    ctest --output-on-failure -j "$JOBS" --timeout 600
    ;;
  bench)
    # The vtk 9.7.2 peer's venv (the benchmark skips those peers, and says so, without it).
    bash "$ROOT/Utilities/setup_bench.sh" "$BUILD" || echo "run.sh: no vtk 9.7.2 peer venv; the benchmark will skip those peers"
    /usr/bin/python3 "$ROOT/Testing/Benchmark/benchmark.py" --build "$BUILD" "${@:2}"
    ;;
  *) echo "usage: run.sh demo|test|build|bench" >&2; exit 2 ;;
esac
