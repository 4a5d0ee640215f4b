"""Smoke test of the benchmark: hybridvr-benchmark on a tiny synthetic scene with two
configurations (rows exist, errors finite, the reference is cached on the second run), a bad
configuration refused, then benchmark.py's report over those rows. No timing assertions."""
import json
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
BINARY_DIR = os.environ.get("HYBRIDVR_BINARY_DIR", os.path.join(HERE, "..", "..", "build"))
EXE = os.environ.get("HYBRIDVR_BENCHMARK", os.path.join(BINARY_DIR, "bin", "hybridvr-benchmark"))
TEMP = os.environ.get("HYBRIDVR_TEMP_DIR")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = os.path.join(TEMP, "benchmark-smoke") if TEMP else str(tmp_path_factory.mktemp("bench"))
    os.makedirs(d, exist_ok=True)
    for name in os.listdir(d):
        if name.endswith((".jsonl", ".exr", ".csv")):
            os.remove(os.path.join(d, name))
    return d


@pytest.fixture(scope="module")
def scene(workdir):
    """A 12^3 float ball, semi-transparent, 40x40 pixels."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    from vtkmodules.vtkCommonCore import VTK_FLOAT
    n = 12
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    img.AllocateScalars(VTK_FLOAT, 1)
    s = img.GetPointData().GetScalars()
    c = (n - 1) / 2.0
    i = 0
    for z in range(n):
        for y in range(n):
            for x in range(n):
                r = math.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2)
                s.SetValue(i, max(0.0, min(1.0, (4.5 - r) / 1.5)))
                i += 1
    w = vtkXMLImageDataWriter()
    w.SetFileName(os.path.join(workdir, "ball.vti"))
    w.SetInputData(img)
    assert w.Write()
    path = os.path.join(workdir, "smoke_scene.json")
    with open(path, "w") as f:
        json.dump({"volume": {"file": "ball.vti"},
                   "transfer_function": {"color": [[0, 0.2, 0.4, 1.0], [1, 1.0, 0.7, 0.3]],
                                         "opacity": [[0, 0.0], [0.1, 0.0], [1, 0.3]]},
                   "camera": {"position": [5.5, -30, 5.5], "focal_point": [5.5, 5.5, 5.5],
                              "view_up": [0, 0, 1], "view_angle": 30},
                   "image": {"width": 40, "height": 40},
                   "sampling": {"sample_distance": 0.5, "slab_steps": 4}}, f)
    return path


def run(args, **kw):
    if not os.path.exists(EXE):
        pytest.fail("hybridvr-benchmark not built: " + EXE)
    return subprocess.run([EXE] + args, capture_output=True, text=True, timeout=80, **kw)


def bench(scene, workdir):
    rows = os.path.join(workdir, "rows.jsonl")
    p = run([scene, "--run", "mapper=hybrid,n=4,sdf=0.5", "--run", "mapper=vtk-gpu,sdf=0.5",
             "--frames", "1", "--rounds", "2", "--warmup", "1", "--output", rows,
             "--csv", os.path.join(workdir, "rows.csv"), "--cache", workdir])
    if p.returncode == 3:
        pytest.skip("no OpenGL window: " + p.stderr.strip())
    assert p.returncode == 0, p.stderr
    with open(rows) as f:
        return [json.loads(l) for l in f if l.strip()], p.stderr


def test_rows_and_cache(scene, workdir):
    rows, err = bench(scene, workdir)
    assert "reference: integrating" in err
    assert [r["mapper"] for r in rows] == ["hybrid", "vtk-gpu"]
    for r in rows:
        assert r["status"] == "ok", r["error"]
        assert r["frames"] == 2 and len(r["times_ms"]) == 2 and r["rounds"] == 2
        for key in ("median_ms", "min_ms", "rmse", "max_abs", "rmse_8bit_reference"):
            assert isinstance(r[key], float) and math.isfinite(r[key]), (key, r[key])
        assert r["psnr"] is None or math.isfinite(r["psnr"])
        assert 0.0 <= r["rmse"] < 0.1, r  # a tiny smooth ball: both mappers are close
        assert r["gl_renderer"] and r["vtk_version"] and r["machine"]
        assert abs(r["sample_distance"] - 0.5) < 1e-12
    h = rows[0]
    assert h["slab_steps"] == 4 and h["gpu_samples"] > 0 and "stages_ms" in h
    assert os.path.exists(h["reference_file"])
    with open(os.path.join(workdir, "rows.csv")) as f:
        lines = f.read().strip().splitlines()
    assert len(lines) == 3 and lines[0].startswith("scene,")
    # Second run: the reference comes from the cache.
    rows2, err2 = bench(scene, workdir)
    assert "reference: cached" in err2
    assert all(r["reference_cached"] for r in rows2)
    assert abs(rows2[1]["rmse"] - rows[1]["rmse"]) < 1e-3


def test_bad_configuration(scene, workdir):
    p = run([scene, "--run", "mapper=hybrid,colour=1"])
    assert p.returncode == 2 and 'unknown configuration key "colour"' in p.stderr
    p = run([scene, "--run", "mapper=nosuch"])
    assert p.returncode == 2 and "unknown mapper" in p.stderr
    p = run([os.path.join(workdir, "missing.json"), "--run", "mapper=vtk-gpu",
             "--output", os.path.join(workdir, "bad.jsonl")])
    assert p.returncode == 4 and "missing.json" in p.stderr
    assert not os.path.exists(os.path.join(workdir, "bad.jsonl"))
    assert not os.path.exists(os.path.join(workdir, "bad.jsonl.part"))


def test_report(scene, workdir):
    rows_file = os.path.join(workdir, "rows.jsonl")
    if not os.path.exists(rows_file):
        bench(scene, workdir)
    out = os.path.join(workdir, "report")
    p = subprocess.run([sys.executable, os.path.join(HERE, "benchmark.py"), "--report-only",
                        rows_file, "--out", out, "--no-copy"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr + p.stdout
    for name in ("results.csv", "results.json", "results.md", "plot.png", "summary.md"):
        assert os.path.getsize(os.path.join(out, name)) > 0, name
    with open(os.path.join(out, "results.md")) as f:
        md = f.read()
    assert "## smoke_scene" in md and "vtk-gpu" in md and "1.00x" in md
    with open(os.path.join(out, "summary.md")) as f:
        assert "smoke_scene" in f.read()
