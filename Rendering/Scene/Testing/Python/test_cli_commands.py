"""The hybridvr commands beside render (orbit, info, bench) and render's outputs in every format
OpenImageIO writes, run as a user runs them ($HYBRIDVR_CLI, no extra environment): what they
write, float outputs that keep alpha 0.001 (hybrid, vtk-gpu, vtk-cpu), progress, and bad input:
exit status 2 (command line) or 1, one line on stderr, nothing written."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import hybridvr
import OpenImageIO as oiio
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

ALPHA = 1.0 - 0.999 ** (1.0 / 15.0)  # 15 units of it: alpha exactly 0.001


def cli():
    path = os.environ.get("HYBRIDVR_CLI", "")
    if not os.path.exists(path):
        pytest.fail("the hybridvr program is not built (HYBRIDVR_CLI=%r)" % path)
    return path


def run(*args, cwd=None, env=None, timeout=240):
    environment = {k: v for k, v in os.environ.items() if k != "LD_LIBRARY_PATH"}
    environment.update(env or {})
    return subprocess.run([cli()] + [str(a) for a in args], cwd=cwd, env=environment,
                          capture_output=True, text=True, timeout=timeout)


def write_vti(path, values):
    image = vtkImageData()
    image.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    array = numpy_support.numpy_to_vtk(values.ravel(), deep=True)
    array.SetName("density")
    image.GetPointData().SetScalars(array)
    writer = vtkXMLImageDataWriter()
    writer.SetInputData(image)
    writer.SetFileName(str(path))
    assert writer.Write() == 1


def read(path, subimage=0):
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    image = oiio.ImageInput.open(str(path), config)
    assert image, oiio.geterror()
    image.seek_subimage(subimage, 0)
    spec = image.spec()
    pixels = np.asarray(image.read_image(format=oiio.FLOAT))
    count = 0
    while image.seek_subimage(count, 0):
        count += 1
    image.close()
    return spec, pixels, count


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    d = tmp_path_factory.mktemp("commands")
    n = 32
    k, j, i = np.mgrid[0:n, 0:n, 0:n]
    r = np.sqrt((i - 11.0) ** 2 + (j - 15.5) ** 2 + (k - 15.5) ** 2)  # off center along x
    write_vti(d / "ball.vti", np.clip(1.0 - r / 10.0, 0, 1).astype(np.float32))
    write_vti(d / "ones.vti", np.ones((16, 16, 16), np.float32))
    (d / "corrupt.vti").write_text("not a VTK file\n")
    (d / "ball.xyz").write_text("unknown\n")
    scene = {"volume": {"file": "ball.vti"},
             "transfer_function": {"color": [[0, 1, 0.5, 0], [1, 1, 1, 1]],
                                   "opacity": [[0, 0], [0.2, 0], [1, 0.8]]},
             "image": {"width": 40, "height": 32}}
    (d / "scene.json").write_text(json.dumps(scene))
    faint = {"volume": {"file": "ones.vti"},
             "transfer_function": {"color": [[0, 1, 1, 1], [2, 1, 1, 1]],
                                   "opacity": [[0, ALPHA], [2, ALPHA]]},
             "camera": {"position": [7.5, 7.5, 100], "focal_point": [7.5, 7.5, 7.5],
                        "view_up": [0, 1, 0], "parallel_projection": True, "parallel_scale": 12},
             "image": {"width": 32, "height": 32}}
    (d / "faint.json").write_text(json.dumps(faint))
    bad = dict(scene, transfer_function={"opacity": [[0.5, 0], [0.2, 1]]})
    (d / "unsorted.json").write_text(json.dumps(bad))
    (d / "corrupt.json").write_text(json.dumps(dict(scene, volume={"file": "corrupt.vti"})))
    return d


@pytest.fixture(scope="module")
def can_render(data, tmp_path_factory):
    result = run("render", data / "scene.json", "-o", tmp_path_factory.mktemp("p") / "p.png")
    if "no OpenGL window" in result.stderr:
        pytest.skip("no OpenGL window backend works here: " + result.stderr.strip())
    assert result.returncode == 0, result.stderr


# ----------------------------------------------------------------------------- help
def test_help():
    top = run("--help")
    assert top.returncode == 0
    for command in ("hybridvr render", "hybridvr orbit", "hybridvr info", "hybridvr bench"):
        assert command in top.stdout
    orbit = run("orbit", "--help")
    assert orbit.returncode == 0 and orbit.stdout.startswith("usage: hybridvr orbit")
    assert "--animation FILE" in orbit.stdout and "--frames N" in orbit.stdout
    info = run("info", "-h")
    assert info.returncode == 0 and info.stdout.startswith("usage: hybridvr info")
    assert "empty space" in info.stdout
    bench = run("bench", "--help")
    assert bench.returncode == 0 and bench.stdout.startswith("usage: hybridvr bench")
    assert "--quick" in bench.stdout  # the benchmark's own options follow


# ----------------------------------------------------------------------------- render outputs
def one_extension_per_format():
    formats = hybridvr.vtkHybridImageFormats
    chosen = {}
    for ext in formats.GetWritableExtensions().split(", "):
        chosen.setdefault(formats.GetFormatName("x" + ext), ext)
    return sorted(chosen.values())


@pytest.mark.parametrize("ext", one_extension_per_format())
def test_render_every_format(data, can_render, tmp_path, ext):
    out = tmp_path / ("out" + ext)
    result = run("render", data / "scene.json", "-o", out)
    assert result.returncode == 0, result.stderr
    spec, pixels, _ = read(out)
    assert (spec.width, spec.height) == (40, 32)
    alpha = hybridvr.vtkHybridImageFormats.KeepsAlpha(str(out))
    assert spec.nchannels == 4 if alpha else spec.nchannels in (3, 4)  # a GIF reads back as RGBA
    assert pixels[..., :3].std() > 0.01
    assert os.listdir(tmp_path) == ["out" + ext]


@pytest.mark.parametrize("mapper", ["hybrid", "vtk-gpu", "vtk-cpu"])
def test_float_outputs_keep_small_alpha(data, can_render, tmp_path, mapper):
    """The issue's case: exact alpha 0.001 writes ~0.001 to EXR and float TIFF, not 0."""
    for ext in (".exr", ".tif", ".fits"):
        out = tmp_path / (mapper + ext)
        result = run("render", data / "faint.json", "-o", out, "--mapper", mapper)
        assert result.returncode == 0, result.stderr
        spec, pixels, _ = read(out)
        assert spec.format == oiio.TypeDesc("float")
        alpha = float(pixels[16, 16, 3])
        if mapper == "hybrid":
            assert abs(alpha - 0.001) < 2e-5, (ext, alpha)
        else:  # VTK's own float value, not an 8-bit step of the window
            assert 0.0002 < alpha < 0.004 and abs(alpha * 255 - round(alpha * 255)) > 0.02, (ext, alpha)
    png = tmp_path / (mapper + ".png")
    assert run("render", data / "faint.json", "-o", png, "--mapper", mapper).returncode == 0
    assert min(abs(read(png)[1][16, 16, 3] - v) for v in (0.0, 1.0 / 255)) < 1e-6


# ----------------------------------------------------------------------------- orbit
def test_orbit(data, can_render, tmp_path):
    result = run("orbit", data / "scene.json", "-o", tmp_path / "f.png", "--frames", "4",
                 "--animation", tmp_path / "orbit.gif", "--fps", "5", "--stats", tmp_path / "s.json")
    assert result.returncode == 0, result.stderr
    assert sorted(os.listdir(tmp_path)) == ["f_0000.png", "f_0001.png", "f_0002.png", "f_0003.png",
                                            "orbit.gif", "s.json"]
    progress = result.stderr.splitlines()
    assert progress == ["hybridvr orbit: frame %d of 4 (%d%%)" % (i, 25 * i) for i in range(1, 5)]
    assert read(tmp_path / "orbit.gif")[2] == 4
    stats = json.loads((tmp_path / "s.json").read_text())
    assert stats["command"] == "orbit" and len(stats["frames"]) == 4
    assert [f["azimuth_degrees"] for f in stats["frames"]] == [0, 90, 180, 270]
    assert all(f["rays"] > 0 and f["file"].endswith("f_%04d.png" % i) for i, f in enumerate(stats["frames"]))
    # Frame 0 is the scene's camera: the image `render` writes.
    assert run("render", data / "scene.json", "-o", tmp_path / "r.png").returncode == 0
    first, rendered = read(tmp_path / "f_0000.png")[1], read(tmp_path / "r.png")[1]
    assert np.abs(first - rendered).max() <= 1.0 / 255 + 1e-6
    assert np.abs(read(tmp_path / "f_0002.png")[1] - first).max() > 0.05  # the camera moved


def test_orbit_patterns_float_and_quiet(data, can_render, tmp_path):
    result = run("orbit", data / "scene.json", "-o", tmp_path / "f%03d.exr", "--frames", "3",
                 "--degrees", "-90", "--elevation", "30", "--quiet", "--mapper", "vtk-gpu")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert sorted(os.listdir(tmp_path)) == ["f000.exr", "f001.exr", "f002.exr"]
    assert read(tmp_path / "f001.exr")[0].format == oiio.TypeDesc("float")


def test_orbit_mp4_needs_ffmpeg(data, can_render, tmp_path):
    result = run("orbit", data / "scene.json", "-o", tmp_path / "f.png", "--frames", "2",
                 "--animation", tmp_path / "o.mp4", "--quiet")
    if hybridvr.vtkHybridImageFormats.FindProgram("ffmpeg"):
        assert result.returncode == 0, result.stderr
        assert os.path.getsize(tmp_path / "o.mp4") > 0
    else:
        assert result.returncode == 2
        assert "needs the ffmpeg program" in result.stderr and "apt-get install ffmpeg" in result.stderr
        assert os.listdir(tmp_path) == []


def test_orbit_interrupted_leaves_nothing(data, can_render, tmp_path):
    process = subprocess.Popen([cli(), "orbit", str(data / "scene.json"), "-o", str(tmp_path / "f.png"),
                                "--frames", "2000", "--animation", str(tmp_path / "a.gif")],
                               stderr=subprocess.PIPE, text=True)
    line = process.stderr.readline()  # the first frame is done
    assert line.startswith("hybridvr orbit: frame 1 of 2000"), line
    process.send_signal(signal.SIGTERM)
    rest = process.stderr.read()
    # It dies of the signal, as an uncaught SIGTERM would (a shell shows 143).
    assert process.wait(timeout=60) == -signal.SIGTERM
    assert "hybridvr: error: interrupted while" in rest
    assert os.listdir(tmp_path) == []  # no frames, no hidden folder, no animation


# ----------------------------------------------------------------------------- info
def test_info(data):
    text = run("info", data / "ball.vti", "--bins", "4")
    assert text.returncode == 0, text.stderr
    assert "dimensions:    32 x 32 x 32 = 32768 voxels" in text.stdout
    assert "array:         density (float, 1 component)" in text.stdout
    assert "histogram:     4 bins" in text.stdout and "empty space:" in text.stdout
    assert "default opacity" in text.stdout
    info = json.loads(run("info", data / "ball.vti", "--json", "--bins", "8").stdout)
    assert info["volume"]["voxels"] == 32768 and len(info["histogram"]) == 8
    assert sum(b["count"] for b in info["histogram"]) == 32768
    assert info["scalars"]["minimum"] == 0.0 and info["scalars"]["maximum"] <= 1.0
    empty = json.loads(run("info", data / "ball.vti", "--json", "--opacity", "0:0,0.5:0,1:1").stdout)
    assert empty["empty_space"]["fraction"] > info["empty_space"]["fraction"]
    assert "--opacity points (3)" in empty["empty_space"]["transfer_function"]
    scene = json.loads(run("info", data / "scene.json", "--json").stdout)
    assert scene["empty_space"]["transfer_function"] == "the scene's opacity"
    assert 0.0 < scene["empty_space"]["fraction"] < 1.0
    preset = json.loads(run("info", data / "ball.vti", "--json", "--preset", "mri").stdout)
    assert preset["empty_space"]["transfer_function"] == "the mri preset"


# ----------------------------------------------------------------------------- bench
def test_bench_delegates(tmp_path):
    fake = tmp_path / "benchmark.py"
    fake.write_text("import sys\nprint(' '.join(sys.argv[1:]))\nsys.exit(3)\n")
    result = run("bench", "--quick", "--scenes", "a,b", env={"HYBRIDVR_BENCHMARK_SCRIPT": str(fake)})
    assert result.returncode == 3
    args = result.stdout.split()
    assert args[0] == "--build" and os.path.isfile(os.path.join(args[1], "bin", "hybridvr"))
    assert args[2:] == ["--quick", "--scenes", "a,b"]
    given = run("bench", "--build", "/x", env={"HYBRIDVR_BENCHMARK_SCRIPT": str(fake)})
    assert given.stdout.split() == ["--build", "/x"]
    missing = run("bench", env={"HYBRIDVR_BENCHMARK_SCRIPT": str(tmp_path / "gone.py")})
    assert missing.returncode == 1
    assert missing.stderr.startswith("hybridvr: error: hybridvr bench runs Testing/Benchmark/benchmark.py")
    assert "HYBRIDVR_BENCHMARK_SCRIPT" in missing.stderr and len(missing.stderr.splitlines()) == 1


# ----------------------------------------------------------------------------- bad input
ORBIT_BAD = {
    "no scene": ([], 2, "no scene file given"),
    "missing scene": (["gone.json", "-o", "{t}/f.png"], 1, "gone.json"),
    "negative frames": (["{d}/scene.json", "-o", "{t}/f.png", "--frames", "-1"], 2,
                        '--frames must be an integer in [1, 100000], got "-1"'),
    "zero frames": (["{d}/scene.json", "-o", "{t}/f.png", "--frames", "0"], 2, "--frames must be"),
    "fractional frames": (["{d}/scene.json", "-o", "{t}/f.png", "--frames", "2.5"], 2, "an integer"),
    "nan degrees": (["{d}/scene.json", "-o", "{t}/f.png", "--degrees", "nan"], 2,
                    '--degrees must be a number in [-3600, 3600], got "nan"'),
    "inf elevation": (["{d}/scene.json", "-o", "{t}/f.png", "--elevation", "inf"], 2, "--elevation"),
    "elevation 90": (["{d}/scene.json", "-o", "{t}/f.png", "--elevation", "90"], 2, "[-89, 89]"),
    "fps 0": (["{d}/scene.json", "-o", "{t}/f.png", "--animation", "{t}/a.gif", "--fps", "0"], 2,
              "--fps must be a number in (0, 100]"),
    "fps without animation": (["{d}/scene.json", "-o", "{t}/f.png", "--fps", "5"], 2,
                              "--fps is the frame rate of --animation"),
    "animation format": (["{d}/scene.json", "-o", "{t}/f.png", "--animation", "{t}/a.avi"], 2,
                         "an animation is written as .gif (OpenImageIO) or .mp4"),
    "animation folder": (["{d}/scene.json", "-o", "{t}/f.png", "--animation", "{t}/no/a.gif"], 1,
                         "animation folder does not exist"),
    "output format": (["{d}/scene.json", "-o", "{t}/f.psd"], 2, 'unsupported output format ".psd"'),
    "output pattern": (["{d}/scene.json", "-o", "{t}/f%s.png"], 2, "a frame pattern is one %d"),
    "output folder": (["{d}/scene.json", "-o", "{t}/no/f.png"], 1, "output folder does not exist"),
    "reference mapper": (["{d}/scene.json", "-o", "{t}/f.png", "--mapper", "reference"], 2,
                         "reference has no window"),
    "unsorted transfer function": (["{d}/unsorted.json", "-o", "{t}/f.png"], 1, "increasing"),
    "corrupt volume": (["{d}/corrupt.json", "-o", "{t}/f.png"], 1, "cannot read volume"),
    "unknown option": (["{d}/scene.json", "-o", "{t}/f.png", "--fast"], 2, "unknown option --fast"),
    "missing value": (["{d}/scene.json", "-o", "{t}/f.png", "--frames"], 2, "--frames needs a value"),
}

INFO_BAD = {
    "no input": ([], 2, "no volume or scene file given"),
    "missing file": (["{d}/gone.vti"], 1, "volume file not found"),
    "unsupported format": (["{d}/ball.xyz"], 1, "unsupported volume format"),
    "corrupt": (["{d}/corrupt.vti"], 1, "cannot read volume"),
    "unsorted scene": (["{d}/unsorted.json"], 1, "increasing"),
    "zero bins": (["{d}/ball.vti", "--bins", "0"], 2, '--bins must be an integer in [1, 1024], got "0"'),
    "negative bins": (["{d}/ball.vti", "--bins", "-3"], 2, "--bins must be"),
    "nan bins": (["{d}/ball.vti", "--bins", "nan"], 2, "--bins must be"),
    "unknown preset": (["{d}/ball.vti", "--preset", "bone"], 2, 'unknown preset "bone"; choose one of'),
    "opacity syntax": (["{d}/ball.vti", "--opacity", "0:0,10"], 2, "SCALAR:OPACITY"),
    "opacity unsorted": (["{d}/ball.vti", "--opacity", "10:0,0:1"], 2, "strictly increasing"),
    "opacity range": (["{d}/ball.vti", "--opacity", "0:2"], 2, "the opacity must be in [0, 1]"),
    "opacity nan": (["{d}/ball.vti", "--opacity", "0:nan"], 2, "finite"),
    "preset and opacity": (["{d}/ball.vti", "--preset", "mri", "--opacity", "0:0"], 2, "not both"),
    "array of a scene": (["{d}/scene.json", "--array", "x"], 2, "--array is for a volume file"),
    "missing array": (["{d}/ball.vti", "--array", "nope"], 1, "nope"),
    "two inputs": (["{d}/ball.vti", "{d}/ball.vti"], 2, "more than one input"),
    "unknown option": (["{d}/ball.vti", "--fast"], 2, "unknown option --fast"),
}


def fill(args, data, tmp):
    return [a.format(d=data, t=tmp) for a in args]


@pytest.mark.parametrize("case", sorted(ORBIT_BAD))
def test_orbit_bad_input(data, tmp_path, case):
    args, code, expected = ORBIT_BAD[case]
    result = run("orbit", *fill(args, data, tmp_path), "--stats", tmp_path / "s.json")
    assert result.returncode == code, (result.returncode, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hybridvr: error: "), result.stderr
    assert expected in lines[0], lines[0]
    assert os.listdir(tmp_path) == []  # nothing written, no temporary left
    assert result.stdout == ""


@pytest.mark.parametrize("case", sorted(INFO_BAD))
def test_info_bad_input(data, tmp_path, case):
    args, code, expected = INFO_BAD[case]
    result = run("info", *fill(args, data, tmp_path), cwd=tmp_path)
    assert result.returncode == code, (result.returncode, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hybridvr: error: "), result.stderr
    assert expected in lines[0], lines[0]
    assert result.stdout == "" and os.listdir(tmp_path) == []
