"""Tests of the hybridvr command-line program ($HYBRIDVR_CLI), run as a subprocess.

The program must run with no extra environment (no LD_LIBRARY_PATH) and with the window
factory's default backend (auto: GLX where an X display answers, else EGL), so these tests run
headless. A machine where no OpenGL backend works skips the rendering tests.
"""
import json
import os
import stat
import subprocess

import numpy as np
import pytest

vtk = pytest.importorskip("vtkmodules.vtkCommonDataModel")
from vtkmodules.util import numpy_support  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter  # noqa: E402

oiio = pytest.importorskip("OpenImageIO")

WIDTH, HEIGHT = 64, 48
BACKGROUND = [0.2, 0.3, 0.4]
STATS_KEYS = ["mapper", "window", "gl_renderer", "width", "height", "frame_ms", "stages_ms",
              "rays", "hole_rays", "gpu_samples", "skipped_samples", "shader_features", "passes"]
STAGES = ["ray_determination", "upload", "slab", "hole_prediction", "hole_filling", "composite"]


def cli_path():
    path = os.environ.get("HYBRIDVR_CLI")
    if not path:
        binary = os.environ.get("HYBRIDVR_BINARY_DIR")
        path = os.path.join(binary, "bin", "hybridvr") if binary else ""
    if not path or not os.path.exists(path):
        pytest.fail("the hybridvr program is not built (HYBRIDVR_CLI=%r)" % path)
    return path


def run(*args, cwd=None):
    """Run the CLI without LD_LIBRARY_PATH; the window is the factory's default
    ($HYBRIDVR_WINDOW where set, else auto: GLX where an X display answers, else EGL)."""
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    return subprocess.run([cli_path()] + [str(a) for a in args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def write_volume(path):
    """32^3 float field: a ball of radius 8 centered in the UPPER half (z) of the box only."""
    n = 32
    k, j, i = np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")
    r = np.sqrt((i - 15.5) ** 2 + (j - 15.5) ** 2 + (k - 23.5) ** 2)
    values = np.clip(1.0 - r / 8.0, 0.0, None).astype(np.float32)
    values[k < 16] = 0.0
    image = vtk.vtkImageData()
    image.SetDimensions(n, n, n)
    image.SetSpacing(1.0, 1.0, 1.0)
    array = numpy_support.numpy_to_vtk(values.ravel(order="C"), deep=True)
    array.SetName("density")
    image.GetPointData().SetScalars(array)
    writer = vtkXMLImageDataWriter()
    writer.SetInputData(image)
    writer.SetFileName(str(path))
    assert writer.Write() == 1


def scene_dict(volume="ball.vti", **extra):
    scene = {
        "volume": {"file": volume},
        "transfer_function": {"color": [[0, 1, 0.5, 0], [1, 1, 1, 1]],
                              "opacity": [[0, 0], [0.05, 0.6], [1, 1]]},
        "image": {"width": WIDTH, "height": HEIGHT, "background": BACKGROUND},
        "sampling": {"sample_distance": 0.5},
    }
    scene.update(extra)
    return scene


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_data")
    write_volume(d / "ball.vti")
    (d / "scene.json").write_text(json.dumps(scene_dict()))
    return d


@pytest.fixture(scope="module")
def can_render(data_dir, tmp_path_factory):
    """Skip the rendering tests where no OpenGL window backend works."""
    out = tmp_path_factory.mktemp("probe") / "probe.png"
    result = run("render", data_dir / "scene.json", "--output", out, "--mapper", "vtk-gpu")
    if result.returncode != 0 and "no OpenGL window" in result.stderr:
        pytest.skip("no OpenGL window backend works here: " + result.stderr.strip())
    assert result.returncode == 0, result.stderr
    return True


def read_image(path):
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)  # the file's RGB as written, not times A
    image = oiio.ImageInput.open(str(path), config)
    assert image, oiio.geterror()
    spec = image.spec()
    pixels = image.read_image(format=oiio.FLOAT)
    image.close()
    return spec, pixels


def check_image(path, float_file):
    spec, pixels = read_image(path)
    assert (spec.width, spec.height) == (WIDTH, HEIGHT)
    assert spec.nchannels == 4
    assert list(spec.channelnames) == ["R", "G", "B", "A"]
    if float_file:
        assert spec.format == oiio.TypeDesc("float")
    assert pixels.shape == (HEIGHT, WIDTH, 4)
    alpha = pixels[:, :, 3]
    assert np.all(np.isfinite(pixels))
    assert alpha.min() >= 0.0 and alpha.max() <= 1.0 + 1e-6
    # Row 0 is the top of the view: the ball (upper half of the volume) is in the top rows.
    top, bottom = alpha[: HEIGHT // 2], alpha[HEIGHT // 2 + 4:]
    assert top.max() > 0.5, "no coverage in the top half: the image is upside down or empty"
    assert bottom.max() < 0.05, "coverage in the bottom half: the image is upside down"
    # Where nothing was hit: the background color, alpha 0.
    empty = alpha == 0.0
    assert empty.sum() > WIDTH * HEIGHT // 4
    rgb = pixels[:, :, :3][empty]
    assert np.allclose(rgb, BACKGROUND, atol=1.0 / 255 + 1e-6)
    # The ball itself: the color transfer function is reddish.
    hit = alpha > 0.5
    assert pixels[:, :, 0][hit].mean() > pixels[:, :, 2][hit].mean()
    return spec, pixels


def check_stats(path, mapper):
    stats = json.loads(path.read_text())
    for key in STATS_KEYS:
        assert key in stats, key
    assert list(stats)[: len(STATS_KEYS)] == STATS_KEYS
    assert sorted(stats["stages_ms"]) == sorted(STAGES)
    assert stats["mapper"] == mapper
    assert (stats["width"], stats["height"]) == (WIDTH, HEIGHT)
    assert isinstance(stats["frame_ms"], float) and stats["frame_ms"] > 0.0
    assert isinstance(stats["shader_features"], list) and isinstance(stats["passes"], list)
    for key in ("rays", "hole_rays", "gpu_samples", "skipped_samples"):
        assert isinstance(stats[key], (int, float)) and stats[key] >= 0
    if mapper == "reference":
        assert stats["window"] == "none"
    else:
        assert stats["window"] in ("egl", "glx", "osmesa")
        assert stats["gl_renderer"]
    if mapper in ("vtk-gpu", "vtk-cpu"):
        assert all(v == 0 for v in stats["stages_ms"].values())
        assert stats["rays"] == 0 and stats["hole_rays"] == 0
        assert stats["shader_features"] == [] and stats["passes"] == []
    return stats


def leftovers(folder, keep):
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


def test_help_and_version():
    result = run("--help")
    assert result.returncode == 0 and result.stderr == ""
    assert "usage: hybridvr render SCENE.json --output" in result.stdout
    result = run("render", "--help")
    assert result.returncode == 0 and "--mapper" in result.stdout
    result = run("--version")
    assert result.returncode == 0 and result.stdout.startswith("hybridvr ")
    assert "VTK 9." in result.stdout


@pytest.mark.parametrize("mapper", ["vtk-gpu", "vtk-cpu"])
@pytest.mark.parametrize("ext", [".png", ".exr", ".tif"])
def test_render(data_dir, can_render, tmp_path, mapper, ext):
    out = tmp_path / ("out" + ext)
    stats = tmp_path / "stats.json"
    result = run("render", data_dir / "scene.json", "--output", out, "--mapper", mapper,
                 "--stats", stats)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    spec, _ = check_image(out, float_file=ext != ".png")
    s = check_stats(stats, mapper)
    assert leftovers(tmp_path, {out.name, stats.name}) == []
    if ext == ".exr":  # typed metadata
        assert spec.getattribute("hybridvr:mapper") == mapper
        assert spec.getattribute("hybridvr:window") == s["window"]
        camera = json.loads(spec.getattribute("hybridvr:camera"))
        assert camera["view_angle"] == 30.0 and len(camera["position"]) == 3
        assert float(spec.getattribute("hybridvr:frame_ms")) > 0.0


def test_render_tiff_and_relative_paths(data_dir, can_render, tmp_path):
    """.tiff, a scene in another folder than its volume, relative output path."""
    sub = tmp_path / "scenes"
    sub.mkdir()
    (sub / "s.json").write_text(json.dumps(scene_dict(volume=str(data_dir / "ball.vti"))))
    result = run("render", "scenes/s.json", "--output", "o.tiff", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    check_image(tmp_path / "o.tiff", float_file=True)


def test_render_reference(data_dir, tmp_path):
    out = tmp_path / "ref.exr"
    stats = tmp_path / "ref.json"
    result = run("render", data_dir / "scene.json", "--output", out, "--mapper", "reference",
                 "--stats", stats)
    if "no reference integrator" in result.stderr:
        pytest.skip("this build has no reference integrator")
    assert result.returncode == 0, result.stderr
    check_image(out, float_file=True)
    s = check_stats(stats, "reference")
    assert s["rays"] > 0


def test_render_hybrid(data_dir, can_render, tmp_path):
    out = tmp_path / "hybrid.png"
    stats = tmp_path / "hybrid.json"
    result = run("render", data_dir / "scene.json", "--output", out, "--mapper", "hybrid",
                 "--stats", stats)
    if "no hybrid mapper" in result.stderr:
        pytest.skip("this build has no hybrid mapper")
    assert result.returncode == 0, result.stderr
    check_image(out, float_file=False)
    s = check_stats(stats, "hybrid")
    assert s["rays"] > 0 and "slab" in s["passes"]


def test_mapper_agreement(data_dir, can_render, tmp_path):
    """vtk-gpu and vtk-cpu see the same thing at the same place (coarse check)."""
    images = {}
    for mapper in ("vtk-gpu", "vtk-cpu"):
        out = tmp_path / (mapper + ".exr")
        assert run("render", data_dir / "scene.json", "--output", out,
                   "--mapper", mapper).returncode == 0
        images[mapper] = read_image(out)[1]
    a, b = images["vtk-gpu"][:, :, 3], images["vtk-cpu"][:, :, 3]
    assert np.abs(a - b).mean() < 0.05
    assert ((a > 0.1) != (b > 0.1)).sum() < 0.05 * a.size


# --- bad input: non-zero exit, exactly one line on stderr, no output and no stats file ---

def unwritable_dir(tmp_path):
    if os.geteuid() == 0:  # root writes anywhere a mode allows nothing: use /proc
        return "/proc"
    d = tmp_path / "readonly"
    d.mkdir()
    d.chmod(stat.S_IRUSR | stat.S_IXUSR)
    return str(d)


def write(path, text):
    path.write_text(text)
    return path


BAD_CASES = {
    # name: (function(tmp_path, data_dir) -> (args, output, stats), exit code, expected text)
    "missing scene": (lambda t, d: ([t / "nope.json"], None, None), 1, "scene file not found"),
    "bad json": (lambda t, d: ([write(t / "s.json", '{"volume": {"file": "x.vti"')], None, None),
                 1, "invalid JSON"),
    "unknown key": (lambda t, d: ([write(t / "s.json", json.dumps(
        {"volume": {"file": str(d / "ball.vti")},
         "transfer_function": {"colour": [[0, 1, 1, 1]]}}))], None, None),
        1, 'unknown key "transfer_function.colour"'),
    "wrong type": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict(volume=str(d / "ball.vti"), camera={"view_angle": "abc"})))], None, None),
        1, '"camera.view_angle" must be a number in [1e-08, 179], got "abc"'),
    "bad range": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict(volume=str(d / "ball.vti"), image={"width": 0})))], None, None),
        1, '"image.width" must be an integer in [1, 16384], got 0'),
    "missing volume": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("gone.vti")))],
                                     None, None), 1, "volume file not found: "),
    "corrupt volume": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("bad.vti")))],
                                     None, None), 1, "cannot read volume "),
    "truncated volume": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("cut.vti")))],
                                       None, None), 1, "cannot read volume "),
    "unsupported extension": (lambda t, d: ([d / "scene.json"], t / "out.jpg", None), 2,
                              'unsupported output format ".jpg"'),
    "no extension": (lambda t, d: ([d / "scene.json"], t / "out", None), 2,
                     "unsupported output format"),
    "unwritable output dir": (lambda t, d: ([d / "scene.json"],
                                            os.path.join(unwritable_dir(t), "o.png"), None), 1,
                              "cannot write to the output folder"),
    "missing output dir": (lambda t, d: ([d / "scene.json"], t / "no" / "o.png", None), 1,
                           "output folder does not exist"),
    "unwritable stats dir": (lambda t, d: ([d / "scene.json"], t / "o.png",
                                           os.path.join(unwritable_dir(t), "s.json")), 1,
                             "cannot write to the statistics folder"),
    "unknown mapper": (lambda t, d: ([d / "scene.json", "--mapper", "fast"], t / "o.png", None), 2,
                       'unknown mapper "fast"'),
    "unknown window": (lambda t, d: ([d / "scene.json", "--window", "wayland"], t / "o.png",
                                     None), 2, 'unknown window backend "wayland"'),
    "unknown option": (lambda t, d: ([d / "scene.json", "--fast"], t / "o.png", None), 2,
                       "unknown option --fast"),
    "blend mode the mapper lacks": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict(volume=str(d / "ball.vti"), blend_mode="average"))), "--mapper", "vtk-cpu"],
        None, None), 1, 'the vtk-cpu mapper cannot render blend_mode "average"'),
}


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_input(data_dir, tmp_path, case):
    make, code, expected = BAD_CASES[case]
    (tmp_path / "bad.vti").write_text("this is not a VTK file\n")
    good = (data_dir / "ball.vti").read_bytes()
    (tmp_path / "cut.vti").write_bytes(good[: len(good) // 2])
    before = set(p.name for p in tmp_path.iterdir())
    args, output, stats = make(tmp_path, data_dir)
    output = output if output is not None else tmp_path / "out.png"
    stats = stats if stats is not None else tmp_path / "stats.json"
    result = run("render", *args, "--output", output, "--stats", stats)
    assert result.returncode == code, (result.returncode, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hybridvr: error: "), lines[0]
    assert expected in lines[0], lines[0]
    assert not os.path.exists(output)
    assert not os.path.exists(stats)
    after = set(p.name for p in tmp_path.iterdir())
    assert after - before <= {"s.json"}, after - before  # no temporary file left behind
    assert result.stdout == ""


def test_usage_errors():
    for args, expected in (([], "no command given"), (["draw"], 'unknown command "draw"'),
                           (["render"], "no scene file given"),
                           (["render", "s.json"], "--output is required"),
                           (["render", "s.json", "--output"], "--output needs a value"),
                           (["render", "s.json", "-o", "a.png", "-o", "b.png"],
                            "--output given twice"),
                           (["render", "a.json", "b.json", "-o", "a.png"],
                            "more than one scene file")):
        result = run(*args)
        assert result.returncode == 2, (args, result.stderr)
        lines = result.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("hybridvr: error: "), result.stderr
        assert expected in lines[0], lines[0]


def test_failure_keeps_existing_output(data_dir, tmp_path):
    """A failed run leaves a file that was already there untouched."""
    out = tmp_path / "out.png"
    out.write_bytes(b"old image")
    stats = tmp_path / "stats.json"
    stats.write_text("old stats")
    scene = write(tmp_path / "s.json", json.dumps(scene_dict("gone.vti")))
    result = run("render", scene, "--output", out, "--stats", stats)
    assert result.returncode == 1
    assert out.read_bytes() == b"old image" and stats.read_text() == "old stats"
