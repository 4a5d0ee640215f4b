"""The vtk 9.7.2 peer of the benchmark (ctest TestHybridBenchmarkPeer): benchmark.py on a tiny
scene with peer_vtk.py running PyPI's vtk in its venv, interleaved with hybridvr-benchmark.

Needs the venv that `bash Utilities/run.sh bench` (Utilities/setup_bench.sh) makes in
BUILD/bench-venv, or $HYBRIDVR_PEER_PYTHON. Without it the test prints "SKIP: ..." and exits with
125, which ctest reports as skipped (the test command does not install the venv)."""
import json
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchmark  # noqa: E402
from test_benchmark_smoke import BINARY_DIR, SIZE, TEMP, make_scenes  # noqa: E402

PEER_PYTHON = os.environ.get("HYBRIDVR_PEER_PYTHON") or benchmark.default_peer_python(BINARY_DIR)


def test_peer_renders_the_same_frames(tmp_path):
    why = benchmark.check_peer(PEER_PYTHON)
    if why:
        pytest.skip("vtk %s peer: %s" % (benchmark.PEER_VTK, why))
    d = os.path.join(TEMP, "benchmark-peer") if TEMP else str(tmp_path)
    scene, _ = make_scenes(d)
    configs = os.path.join(d, "configs.json")
    with open(configs, "w") as f:
        json.dump({"cxx": [{"mapper": "hybrid", "sdf": 1}, {"mapper": "vtk-gpu", "sdf": 1}],
                   "peer": [{"mapper": "vtk-gpu", "sdf": 1}, {"mapper": "vtk-cpu", "sdf": 1},
                            {"mapper": "vtk-cpu", "sdf": 1, "isd": 2}]}, f)
    out = os.path.join(d, "out")
    p = subprocess.run([sys.executable, os.path.join(HERE, "benchmark.py"), "--build", BINARY_DIR,
                        "--scene", scene, "--sizes", str(SIZE), "--configs", configs,
                        "--frames", "2", "--warmup", "1", "--rounds", "2", "--out", out,
                        "--cache", os.path.join(d, "cache"), "--no-copy",
                        "--peer-python", PEER_PYTHON],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr + p.stdout
    assert "SKIPPED" not in p.stderr
    rows = benchmark.read_rows(os.path.join(out, "rows", "smoke_scene-%dx%d.peer.jsonl" % (SIZE, SIZE)))
    assert [(r["mapper"], r["round"]) for r in rows] == [
        ("vtk-gpu", 0), ("vtk-cpu", 0), ("vtk-cpu", 0), ("vtk-gpu", 1), ("vtk-cpu", 1), ("vtk-cpu", 1)]
    assert all(r["vtk_version"] == benchmark.PEER_VTK and r["status"] == "ok" for r in rows)
    assert all(r["window"] == "vtkEGLRenderWindow" and len(r["times_ms"]) == 2 for r in rows)
    with open(os.path.join(out, "results.json")) as f:
        configs = {(c["family"], c["process"]): c for c in json.load(f)["configs"]}
    gpu91 = next(c for (fam, _), c in configs.items() if fam.startswith("vtk-gpu 9.1"))
    gpu97 = configs[("vtk-gpu " + benchmark.PEER_VTK, "peer_vtk.py")]
    # Same scene, same poses, same GPU ray caster: the two VTKs agree to 8-bit rounding.
    assert math.isfinite(gpu97["rmse"]) and abs(gpu97["rmse"] - gpu91["rmse"]) < 2e-3, (gpu91, gpu97)
    assert gpu97["probe_frames"] == gpu91["probe_frames"]
    with open(os.path.join(out, "summary.md")) as f:
        summary = f.read()
    assert "VTK %s GPU sd=1" % benchmark.PEER_VTK in summary
    assert "VTK %s fixed-point sd=1" % benchmark.PEER_VTK in summary
    # The image sample distance reaches the peer's mapper: a ray every 2 pixels changes the image.
    assert "isd=2" in rows[2]["label"] and "isd=2" not in rows[1]["label"]
    with open(os.path.join(out, "results.json")) as f:
        cpu97 = {c["label"]: c for c in json.load(f)["configs"]
                 if c["process"] == "peer_vtk.py" and c["mapper"] == "vtk-cpu"}
    one, two = cpu97[rows[1]["label"]], cpu97[rows[2]["label"]]
    assert math.isfinite(two["rmse"]) and abs(two["rmse"] - one["rmse"]) > 1e-4, (one, two)


if __name__ == "__main__":
    why = benchmark.check_peer(PEER_PYTHON)
    if why:
        print("SKIP: vtk %s peer: %s" % (benchmark.PEER_VTK, why))
        sys.exit(125)
    sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", "-rs", __file__]))
