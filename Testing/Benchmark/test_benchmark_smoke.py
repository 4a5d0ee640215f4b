"""Smoke test of the benchmark (no timing assertions, no vtk 9.7.2 venv needed):
hybridvr-benchmark on a tiny synthetic scene along the orbit path (rows per configuration and
round, probe images in the last round, references cached on the second run), the fly-through and
static paths, the knob table, bad configurations refused, the --interleave protocol, the one
scoring function against vtkOIIOImageCompare, then benchmark.py end to end (its report, and the
vtk 9.7.2 peers skipped visibly when their venv is missing). The peers themselves:
test_benchmark_peer.py (ctest TestHybridBenchmarkPeer, skipped without the venv)."""
import json
import math
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_report  # noqa: E402

BINARY_DIR = os.environ.get("HYBRIDVR_BINARY_DIR", os.path.join(HERE, "..", "..", "build"))
EXE = os.environ.get("HYBRIDVR_BENCHMARK", os.path.join(BINARY_DIR, "bin", "hybridvr-benchmark"))
TEMP = os.environ.get("HYBRIDVR_TEMP_DIR")
SIZE = 40


def make_scenes(d):
    """A 12^3 float ball, semi-transparent, 40x40: seen from outside, and from inside."""
    from vtkmodules.vtkCommonCore import VTK_FLOAT
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    os.makedirs(d, exist_ok=True)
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
    w.SetFileName(os.path.join(d, "ball.vti"))
    w.SetInputData(img)
    assert w.Write()
    scene = {"volume": {"file": "ball.vti"},
             "transfer_function": {"color": [[0, 0.2, 0.4, 1.0], [1, 1.0, 0.7, 0.3]],
                                   "opacity": [[0, 0.0], [0.1, 0.0], [1, 0.3]]},
             "camera": {"position": [5.5, -30, 5.5], "focal_point": [5.5, 5.5, 5.5],
                        "view_up": [0, 0, 1], "view_angle": 30},
             "image": {"width": SIZE, "height": SIZE},
             "sampling": {"sample_distance": 0.5, "slab_steps": 4}}
    outside = os.path.join(d, "smoke_scene.json")
    with open(outside, "w") as f:
        json.dump(scene, f)
    scene["camera"] = {"position": [5.5, 2.0, 5.5], "focal_point": [5.5, 9.0, 5.5],
                       "view_up": [0, 0, 1], "view_angle": 60}
    inside = os.path.join(d, "smoke_inside.json")
    with open(inside, "w") as f:
        json.dump(scene, f)
    return outside, inside


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = os.path.join(TEMP, "benchmark-smoke") if TEMP else str(tmp_path_factory.mktemp("bench"))
    if os.path.isdir(d):
        import shutil
        shutil.rmtree(d)
    os.makedirs(d)
    return d


@pytest.fixture(scope="module")
def scenes(workdir):
    return make_scenes(workdir)


def run(args, **kw):
    if not os.path.exists(EXE):
        pytest.fail("hybridvr-benchmark not built: " + EXE)
    return subprocess.run([EXE] + args, capture_output=True, text=True, timeout=120, **kw)


def read_jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def bench(scene, workdir, extra=(), name="rows"):
    rows = os.path.join(workdir, name + ".jsonl")
    p = run([scene, "--run", "mapper=hybrid,n=4,sdf=0.5", "--run", "mapper=vtk-gpu,sdf=0.5",
             "--frames", "3", "--rounds", "2", "--warmup", "1", "--probes", "2",
             "--output", rows, "--cache", workdir, "--export", os.path.join(workdir, name + ".peer.json")]
            + list(extra))
    if p.returncode == 3:
        pytest.skip("no OpenGL window: " + p.stderr.strip())
    assert p.returncode == 0, p.stderr
    return read_jsonl(rows), p.stderr


def test_orbit_rows_probes_and_cache(scenes, workdir):
    rows, err = bench(scenes[0], workdir)
    assert "path orbit, 2 probe frames, 0 references cached" in err
    assert [(r["mapper"], r["round"]) for r in rows] == [
        ("hybrid", 0), ("vtk-gpu", 0), ("hybrid", 1), ("vtk-gpu", 1)]
    for r in rows:
        assert r["status"] == "ok", r["error"]
        assert len(r["times_ms"]) == 3 and len(r["warmup_ms"]) == 1 and r["rounds"] == 2
        assert all(t > 0 for t in r["times_ms"])
        assert r["path"]["kind"] == "orbit" and r["gl_renderer"] and r["vtk_version"]
        assert abs(r["sample_distance"] - 0.5) < 1e-12
        # Probes only in the last round: frames warmup + floor((i + 0.5) * 3 / 2) = 1, 3.
        assert [p["frame"] for p in r["probes"]] == ([1, 3] if r["round"] == 1 else [])
        for p in r["probes"]:
            assert os.path.getsize(p["image"]) == SIZE * SIZE * 16
            assert os.path.getsize(p["reference"]) == SIZE * SIZE * 16
    h = rows[2]
    assert h["knobs"]["slab_steps"] == 4 and h["knobs"]["hole_fill"] == "pixels"
    assert len(h["frame_stats"]) == 3 and "stages_ms" in h["frame_stats"][0]
    assert rows[1]["knobs"] is None and "frame_stats" not in rows[1]
    # The camera moves: every pose differs, and the two probes have two references.
    with open(os.path.join(workdir, "rows.peer.json")) as f:
        peer = json.load(f)
    positions = [tuple(p["position"]) for p in peer["poses"]]
    assert len(positions) == 4 and len(set(positions)) == 4
    assert peer["warmup"] == 1 and peer["frames"] == 3 and peer["rounds"] == 2
    assert len({p["reference"] for p in peer["probes"]}) == 2
    assert os.path.exists(peer["volume_file"]) and peer["opacity"] and peer["color"]
    # Second run: the references come from the cache, the images are the same.
    rows2, err2 = bench(scenes[0], workdir, name="rows2")
    assert "2 references cached" in err2
    e1 = bench_report.probe_error(rows[3]["probes"], SIZE, SIZE)
    e2 = bench_report.probe_error(rows2[3]["probes"], SIZE, SIZE)
    assert abs(e1["rmse"] - e2["rmse"]) < 1e-6


def test_probe_error_is_the_projects_rmse(scenes, workdir):
    """The one scoring function agrees with vtkOIIOImageCompare (RMSE over RGBA)."""
    rows_file = os.path.join(workdir, "rows.jsonl")
    if not os.path.exists(rows_file):
        bench(scenes[0], workdir)
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    import hybridvr

    def image(path):
        img = vtkImageData()
        img.SetDimensions(SIZE, SIZE, 1)
        img.GetPointData().SetScalars(numpy_to_vtk(np.fromfile(path, "<f4").reshape(-1, 4), deep=True))
        return img

    for r in read_jsonl(rows_file):
        for p in r["probes"]:
            e = bench_report.probe_error([p], SIZE, SIZE)
            assert math.isfinite(e["rmse"]) and 0.0 <= e["rmse"] < 0.1, r  # a tiny smooth ball
            compare = hybridvr.vtkOIIOImageCompare()
            assert compare.CompareImages(image(p["image"]), image(p["reference"]))
            assert abs(compare.GetRMSE() - e["rmse"]) < 1e-6, (compare.GetRMSE(), e)
        if r["probes"]:
            pooled = bench_report.probe_error(r["probes"], SIZE, SIZE)
            singles = [bench_report.probe_error([p], SIZE, SIZE)["rmse"] for p in r["probes"]]
            assert abs(pooled["rmse"] - math.sqrt(sum(x * x for x in singles) / len(singles))) < 1e-9
            assert abs(pooled["rmse_max"] - max(singles)) < 1e-12


def test_fly_and_static_paths(scenes, workdir):
    out = os.path.join(workdir, "paths")
    os.makedirs(out, exist_ok=True)
    fly = os.path.join(out, "fly.peer.json")
    p = run([scenes[1], "--run", "mapper=hybrid,sdf=1", "--frames", "2", "--warmup", "1",
             "--rounds", "1", "--output", os.path.join(out, "fly.jsonl"), "--cache", out,
             "--export", fly])
    assert p.returncode == 0, p.stderr
    with open(fly) as f:
        poses = json.load(f)["poses"]
    assert json.load(open(fly))["path"]["kind"] == "fly"  # auto: the camera is inside the ball
    ys = [pose["position"][1] for pose in poses]
    assert ys[0] == pytest.approx(2.0) and ys[1] > ys[0] and ys[2] > ys[1]  # moving forward
    static = os.path.join(out, "static.peer.json")
    p = run([scenes[0], "--run", "mapper=vtk-cpu,sdf=1", "--frames", "2", "--warmup", "1",
             "--rounds", "1", "--path", "static", "--output", os.path.join(out, "static.jsonl"),
             "--cache", out, "--export", static])
    assert p.returncode == 0, p.stderr
    with open(static) as f:
        doc = json.load(f)
    assert doc["path"]["kind"] == "static" and len(doc["probes"]) == 1
    assert len({json.dumps(pose) for pose in doc["poses"]}) == 1


def test_knob_table(scenes, workdir):
    rows_file = os.path.join(workdir, "knobs.jsonl")
    p = run([scenes[0], "--run", "mapper=hybrid,tile=32,hole_fill=points,hp=off,ot=0.99,sdf=2",
             "--frames", "1", "--warmup", "0", "--rounds", "1", "--output", rows_file,
             "--cache", workdir])
    assert p.returncode == 0, p.stderr
    (r,) = read_jsonl(rows_file)
    k = r["knobs"]
    assert k["tile_size"] == 32 and k["hole_fill"] == "points" and k["hole_prediction"] is False
    assert k["opacity_threshold"] == pytest.approx(0.99) and k["slab_steps"] == 4  # scene's N
    assert r["label"] == "hybrid tile=32 hole_fill=points hp=0 ot=0.99 sd=2vox"


def test_image_sample_distance(scenes, workdir):
    """isd is every mapper's ImageSampleDistance: the hybrid mapper casts a ray every 2 pixels
    (its statistics say so), VTK's mappers take it too, and the labels name it."""
    rows_file = os.path.join(workdir, "isd.jsonl")
    p = run([scenes[0], "--run", "mapper=hybrid,isd=2,sdf=1", "--run", "mapper=vtk-cpu,isd=2,sdf=1",
             "--run", "mapper=vtk-gpu,isd=2,sdf=1", "--run", "mapper=hybrid,sdf=1",
             "--frames", "1", "--warmup", "0", "--rounds", "1", "--probes", "1",
             "--output", rows_file, "--cache", workdir, "--probe-dir", workdir])
    assert p.returncode == 0, p.stderr
    rows = read_jsonl(rows_file)
    assert [r["label"] for r in rows] == ["hybrid isd=2 sd=1vox", "vtk-cpu isd=2 sd=1vox",
                                          "vtk-gpu isd=2 sd=1vox", "hybrid sd=1vox"]
    assert all(r["status"] == "ok" for r in rows), rows
    assert rows[0]["frame_stats"][-1]["ray_width"] == SIZE // 2
    assert rows[3]["frame_stats"][-1]["ray_width"] == SIZE
    scored = bench_report.score_rows(rows)
    assert all(math.isfinite(r["error_metrics"]["rmse"]) for r in scored)
    p = run([scenes[0], "--run", "mapper=vtk-cpu,isd=0.5"])
    assert p.returncode == 2 and 'configuration key "isd"' in p.stderr, p.stderr


def test_bad_configuration(scenes, workdir):
    p = run([scenes[0], "--run", "mapper=hybrid,colour=1"])
    assert p.returncode == 2 and 'unknown configuration key "colour"' in p.stderr
    p = run([scenes[0], "--run", "mapper=nosuch"])
    assert p.returncode == 2 and "unknown mapper" in p.stderr
    p = run([scenes[0], "--run", "mapper=vtk-gpu,n=8"])
    assert p.returncode == 2 and "hybrid mapper only" in p.stderr
    p = run([scenes[0], "--run", "mapper=hybrid,hole_fill=lines"])
    assert p.returncode == 2 and '"points", "pixels"' in p.stderr
    p = run([scenes[0], "--run", "mapper=hybrid", "--path", "spiral"])
    assert p.returncode == 2 and "unknown path" in p.stderr
    p = run([os.path.join(workdir, "missing.json"), "--run", "mapper=vtk-gpu",
             "--output", os.path.join(workdir, "bad.jsonl")])
    assert p.returncode == 4 and "missing.json" in p.stderr
    assert not os.path.exists(os.path.join(workdir, "bad.jsonl"))
    assert not os.path.exists(os.path.join(workdir, "bad.jsonl.part"))


def test_interleave_protocol(scenes, workdir):
    rows_file = os.path.join(workdir, "interleave.jsonl")
    proc = subprocess.Popen([EXE, scenes[0], "--run", "mapper=vtk-cpu,sdf=1", "--frames", "1",
                             "--warmup", "0", "--rounds", "3", "--output", rows_file,
                             "--cache", workdir, "--interleave"],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "ready"
        assert not os.path.exists(rows_file) and os.path.exists(rows_file + ".part")
        proc.stdin.write("round\n")
        proc.stdin.flush()
        assert proc.stdout.readline().strip() == "done 0"
        proc.stdin.close()  # EOF: the run ends after one of three rounds
        assert proc.wait(timeout=60) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert [r["round"] for r in read_jsonl(rows_file)] == [0]


def test_driver_and_report_without_peer_venv(scenes, workdir):
    """benchmark.py end to end on the tiny scene; no venv: the peers are skipped, visibly."""
    configs = os.path.join(workdir, "configs.json")
    with open(configs, "w") as f:
        json.dump({"cxx": [{"mapper": "hybrid", "sdf": 0.5}, {"mapper": "hybrid", "sdf": 2},
                           {"mapper": "hybrid", "sdf": 2, "hp": False},
                           {"mapper": "vtk-gpu", "sdf": 0.5}, {"mapper": "vtk-cpu", "sdf": 1}],
                   "peer": [{"mapper": "vtk-gpu", "sdf": 0.5}]}, f)
    out = os.path.join(workdir, "driver")
    p = subprocess.run([sys.executable, os.path.join(HERE, "benchmark.py"), "--build", BINARY_DIR,
                        "--scene", scenes[0], "--sizes", str(SIZE), "--configs", configs,
                        "--frames", "2", "--warmup", "1", "--rounds", "2", "--out", out,
                        "--cache", os.path.join(workdir, "cache"), "--no-copy",
                        "--peer-python", os.path.join(workdir, "no-venv", "bin", "python")],
                       capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stderr + p.stdout
    assert "vtk 9.7.2 peers SKIPPED: no virtual environment" in p.stderr
    for name in ("results.csv", "results.json", "results.md", "plot.png", "summary.md"):
        assert os.path.getsize(os.path.join(out, name)) > 0, name
    assert not os.path.exists(os.path.join(out, "probes", "smoke_scene-40x40"))  # scored, removed
    with open(os.path.join(out, "summary.md")) as f:
        summary = f.read()
    assert "vtk 9.7.2 peers SKIPPED" in summary
    assert "| smoke_scene | 40x40 |" in summary and "VTK 9.1.0 GPU sd=0.5" in summary
    assert "ray_determination" in summary  # the hybrid stage table
    with open(os.path.join(out, "results.json")) as f:
        configs = json.load(f)["configs"]
    assert len(configs) == 5 and all(c["status"] == "ok" for c in configs)
    assert all(c["rounds"] == 2 and c["frames_timed"] == 4 for c in configs)
    assert all(math.isfinite(c["rmse"]) and c["rmse_max"] >= c["rmse"] - 1e-12 for c in configs)
    # The report again from the rows alone.
    rows = [os.path.join(out, "rows", n) for n in os.listdir(os.path.join(out, "rows"))
            if n.endswith(".jsonl")]
    p = subprocess.run([sys.executable, os.path.join(HERE, "benchmark.py"), "--report-only"] + rows
                       + ["--out", os.path.join(workdir, "report"), "--no-copy"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr + p.stdout
    with open(os.path.join(workdir, "report", "results.md")) as f:
        assert "## smoke_scene 40x40" in f.read()
