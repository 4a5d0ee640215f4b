"""Tests of the hybridvr command-line program ($HYBRIDVR_CLI), run as a subprocess.

The program must run with no extra environment (no LD_LIBRARY_PATH) and with the window
factory's default backend (auto: GLX where an X display answers, else EGL), so these tests run
headless. A machine where no OpenGL backend works skips the rendering tests.
"""
import json
import os
import signal
import stat
import subprocess
import time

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
    "unsupported extension": (lambda t, d: ([d / "scene.json"], t / "out.psd", None), 2,
                              'unsupported output format ".psd"'),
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
    # Hostile and careless input (issue 10): sizes checked before any allocation, files that are
    # not regular refused before they are opened (a FIFO would block until the timeout), camera
    # values and limits named by their key.
    "nested 100000 deep": (lambda t, d: ([write(t / "s.json", '{"volume": {"file": "x.vti"}, '
                                                '"camera": {"view_angle": ' + "[" * 100000 +
                                                "]" * 100000 + "}}")], None, None), 1,
                           '"camera.view_angle" must be a number in [1e-08, 179], got [[[['),
    "huge nhdr": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("huge.nhdr")))], None,
                                None), 1,
                  "huge.nhdr: its 100000 x 100000 x 100000 voxels of 1 byte need 909.5 TiB, more "
                  "than the volume size limit of "),
    "huge mhd": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("huge.mhd")))], None,
                               None), 1, "huge.mhd: its 100000 x 100000 x 100000 voxels of 1 byte"),
    "huge vti extent": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict("huge.vti")))],
                                      None, None), 1,
                        "huge.vti: its 100000 x 100000 x 100000 voxels of 4 bytes need 3638.0 TiB"),
    "volume is /dev/zero": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict("/dev/zero")))], None, None), 1,
        "cannot read volume /dev/zero: not a regular file (a character device)"),
    "volume links to /dev/urandom": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict("random.nrrd")))], None, None), 1,
        "random.nrrd: not a regular file (a link to /dev/urandom, a character device)"),
    "volume is a FIFO": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict("fifo.nrrd")))], None, None), 1, "fifo.nrrd: not a regular file (a FIFO)"),
    "data file is a FIFO": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict("fifo_data.nhdr")))], None, None), 1,
        "fifo_data.nhdr: its data file %s is not a regular file (a FIFO)"),
    "volume file is a folder": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict("folder.vti")))], None, None), 1,
        "folder.vti: the folder holds no files (a folder volume must be one DICOM series)"),
    "scene is a FIFO": (lambda t, d: ([t / "fifo.json"], None, None), 1,
                        "the scene is not a regular file: %s (a FIFO)"),
    "scene is a folder": (lambda t, d: ([t / "folder.vti"], None, None), 1,
                          "the scene is a folder, not a file: "),
    "camera at 1e300": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict(
        volume=str(d / "ball.vti"), camera={"position": [1e300, 0, 0]})))], None, None), 1,
        '"camera.position" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1e+300,0,0]'),
    "view angle past 179": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict(
        volume=str(d / "ball.vti"), camera={"view_angle": 179.5})))], None, None), 1,
        '"camera.view_angle" must be a number in [1e-08, 179], got 179.5'),
    "sample distance 1e-6": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict(
        volume=str(d / "ball.vti"), sampling={"sample_distance": 1e-6})))], None, None), 1,
        '"sampling.sample_distance" 1e-06 asks for up to 53693575.03 samples per ray across the '
        'volume (its diagonal is 53.69357503); the limit is 16777216 samples per ray: use at '
        'least 3.200386467e-06'),
    "image too large": (lambda t, d: ([write(t / "s.json", json.dumps(scene_dict(
        volume=str(d / "ball.vti"), image={"width": 16384, "height": 16384})))], None, None), 1,
        '"image.width" x "image.height" must be at most 67108864 pixels (8192 x 8192), got '
        '16384 x 16384'),
    "blend mode the mapper lacks": (lambda t, d: ([write(t / "s.json", json.dumps(
        scene_dict(volume=str(d / "ball.vti"), blend_mode="average"))), "--mapper", "vtk-cpu"],
        None, None), 1, 'the vtk-cpu mapper cannot render blend_mode "average"'),
}


def write_hostile_files(folder):
    """The files of the hostile cases: headers that declare 10^15 voxels, FIFOs, device links."""
    (folder / "huge.raw").write_text("x")
    (folder / "huge.nhdr").write_text(  # the 6-line header that corrupted the heap
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n"
        "data file: huge.raw\n")
    (folder / "huge.mhd").write_text(
        "ObjectType = Image\nNDims = 3\nDimSize = 100000 100000 100000\n"
        "ElementType = MET_UCHAR\nElementDataFile = huge.raw\n")
    (folder / "huge.vti").write_text(
        '<?xml version="1.0"?>\n<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian">'
        '<ImageData WholeExtent="0 99999 0 99999 0 99999" Origin="0 0 0" Spacing="1 1 1">'
        '<Piece Extent="0 99999 0 99999 0 99999"><PointData Scalars="d"><DataArray type="Float32" '
        'Name="d" format="ascii">0</DataArray></PointData></Piece></ImageData></VTKFile>\n')
    os.mkfifo(folder / "fifo.nrrd")
    os.mkfifo(folder / "fifo.json")
    os.symlink("/dev/urandom", folder / "random.nrrd")
    (folder / "fifo_data.nhdr").write_text(
        "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
        "data file: fifo.nrrd\n\n")
    (folder / "folder.vti").mkdir()


@pytest.mark.parametrize("case", sorted(BAD_CASES))
def test_bad_input(data_dir, tmp_path, case):
    make, code, expected = BAD_CASES[case]
    (tmp_path / "bad.vti").write_text("this is not a VTK file\n")
    good = (data_dir / "ball.vti").read_bytes()
    (tmp_path / "cut.vti").write_bytes(good[: len(good) // 2])
    write_hostile_files(tmp_path)
    if "%s" in expected:
        expected = expected % (tmp_path / ("fifo.json" if "scene" in case else "fifo.nrrd"))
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


def test_stats_to_a_device_refused(data_dir, tmp_path):
    """--stats /dev/null: as root, renaming the finished file onto it would replace the device
    with a regular file; only regular files are written over."""
    result = run("render", data_dir / "scene.json", "--output", tmp_path / "o.png",
                 "--stats", "/dev/null")
    assert result.returncode == 1
    assert result.stderr.splitlines() == [
        "hybridvr: error: statistics /dev/null is not a regular file (a character device); "
        "hybridvr writes regular files only"]
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert leftovers(tmp_path, set()) == []


def hidden_files(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_sigterm_while_writing(data_dir, can_render, tmp_path):
    """SIGTERM while the image is written: the writer finishes its own temporary file, then every
    temporary is removed, one line is printed and the program dies of the signal (shell status
    143). A 2048 x 2048 PNG takes a while to encode: the signal is sent as soon as the first
    hidden file of the image appears."""
    scene = write(tmp_path / "big.json", json.dumps(scene_dict(
        volume=str(data_dir / "ball.vti"), image={"width": 2048, "height": 2048})))
    out = tmp_path / "big.png"
    stats = tmp_path / "big_stats.json"
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    process = subprocess.Popen([cli_path(), "render", str(scene), "--output", str(out),
                                "--mapper", "vtk-gpu", "--stats", str(stats)],
                               env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    seen = []
    while process.poll() is None and time.monotonic() < deadline and not seen:
        # The image's temporaries (the CLI's, the writer's), not the early probe of the folder.
        seen = [name for name in hidden_files(tmp_path) if "big.png" in name]
        time.sleep(0.002)
    assert seen, "no temporary file appeared (exit %r)" % process.poll()
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=120)
    assert process.returncode == -signal.SIGTERM, (process.returncode, err)
    assert err.splitlines() == ["hybridvr: error: interrupted while writing the image"], err
    assert hidden_files(tmp_path) == [], "temporary files left: %s" % hidden_files(tmp_path)
    assert not out.exists() and not stats.exists()


def test_sigint_while_rendering(data_dir, tmp_path):
    """SIGINT during a long render: no file at all, one line, death by the signal (status 130)."""
    scene = write(tmp_path / "slow.json", json.dumps(scene_dict(
        volume=str(data_dir / "ball.vti"), image={"width": 4096, "height": 4096})))
    out = tmp_path / "slow.exr"
    env = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    process = subprocess.Popen([cli_path(), "render", str(scene), "--output", str(out),
                                "--mapper", "reference"],
                               env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(2.0)
    assert process.poll() is None, "the reference render of 4096 x 4096 ended within 2 s"
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == -signal.SIGINT, (process.returncode, err)
    assert err.splitlines() == ["hybridvr: error: interrupted while rendering (reference)"], err
    assert leftovers(tmp_path, {scene.name}) == []
