"""hybridvr.simple as a script uses it: every volume format it opens, presets and points,
camera operations and paths, screenshots in several formats with their statistics (float
formats keep alpha 0.001 with hybrid, vtk-gpu and vtk-cpu), batches over files and camera
positions, animations, and bad input at every entry point: a clear exception, nothing written,
nothing changed, the layer usable afterwards."""
import io
import json
import math
import os

import numpy as np
import pytest

import OpenImageIO as oiio
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkMetaImageWriter, vtkNIFTIImageWriter
from vtkmodules.vtkIOLegacy import vtkStructuredPointsWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

from hybridvr import simple as hs

try:
    PROBE = hs.CreateView(size=(8, 8))
except hs.HybridVRError as error:
    pytest.exit("SKIP: no OpenGL window works here: %s" % error, returncode=125)

SIZE = 48


def ball(n=24):
    k, j, i = np.mgrid[0:n, 0:n, 0:n]
    r = np.sqrt((i - (n - 1) / 2) ** 2 + (j - (n - 1) / 2) ** 2 + (k - (n - 1) / 2) ** 2)
    return (np.clip(1.0 - r / (0.4 * n), 0, 1) * 1000).astype(np.uint16)


def vtk_image(values, spacing=(1, 1, 1)):
    image = vtkImageData()
    image.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    image.SetSpacing(spacing)
    array = numpy_support.numpy_to_vtk(values.ravel(), deep=True)
    array.SetName("density")
    image.GetPointData().SetScalars(array)
    return image


def write(writer, image, path):
    writer.SetInputData(image)
    writer.SetFileName(str(path))
    writer.Write()
    return path


def write_nrrd(path, values):
    with open(path, "wb") as out:
        out.write(("NRRD0004\ntype: unsigned short\ndimension: 3\nsizes: %d %d %d\n"
                   "spacings: 1 1 1\nendian: little\nencoding: raw\n\n"
                   % (values.shape[2], values.shape[1], values.shape[0])).encode())
        out.write(values.astype("<u2").tobytes())
    return path


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("simple")
    image = vtk_image(ball())
    paths = {
        "vti": write(vtkXMLImageDataWriter(), image, d / "ball.vti"),
        "mhd": write(vtkMetaImageWriter(), image, d / "ball.mhd"),
        "nii.gz": write(vtkNIFTIImageWriter(), image, d / "ball.nii.gz"),
        "vtk": write(vtkStructuredPointsWriter(), image, d / "ball.vtk"),
        "nrrd": write_nrrd(d / "ball.nrrd", ball()),
    }
    (d / "corrupt.vti").write_text("this is not a VTK file\n")
    (d / "ball.xyz").write_text("unknown format\n")
    return d, paths


@pytest.fixture
def view():
    view = hs.CreateView(size=(SIZE, SIZE))
    yield view
    view.Close()


def read(path):
    config = oiio.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    image = oiio.ImageInput.open(str(path), config)
    assert image, oiio.geterror()
    spec = image.spec()
    pixels = image.read_image(format=oiio.FLOAT)
    image.close()
    return spec, np.asarray(pixels)


def listing(folder):
    return sorted(os.listdir(folder))


# ----------------------------------------------------------------------------- volumes
def test_open_every_format(files):
    _, paths = files
    for name, path in paths.items():
        volume = hs.OpenVolume(path)
        assert volume.Dimensions == [24, 24, 24], name
        assert volume.Range == [0.0, float(ball().max())], name
        assert hs.GetActiveVolume() is volume


def test_open_bad_files(files):
    d, _ = files
    with pytest.raises(FileNotFoundError, match="volume file not found: .*gone.vti"):
        hs.OpenVolume(d / "gone.vti")
    with pytest.raises(ValueError, match="unsupported volume format"):
        hs.OpenVolume(d / "ball.xyz")
    with pytest.raises(hs.HybridVRError, match="cannot read volume"):
        hs.OpenVolume(d / "corrupt.vti")
    with pytest.raises(hs.HybridVRError, match="array"):
        hs.OpenVolume(d / "ball.vti", array="no-such-array")
    with pytest.raises(ValueError, match="needs a file name"):
        hs.OpenVolume(None)
    with pytest.raises(ValueError, match="3D array"):
        hs.VolumeFromArray(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="spacing must be > 0"):
        hs.VolumeFromArray(np.zeros((4, 4, 4)), spacing=(1, -1, 1))
    with pytest.raises(ValueError, match="finite"):
        hs.VolumeFromArray(np.zeros((4, 4, 4)), origin=(0, float("nan"), 0))
    assert hs.OpenVolume(d / "ball.vti").Dimensions == [24, 24, 24]  # still usable


def test_info(files, view):
    volume = hs.OpenVolume(files[1]["vti"])
    info = hs.Info(volume, bins=4)
    assert info["dimensions"] == [24, 24, 24] and info["type"] == "unsigned short"
    assert sum(b["count"] for b in info["histogram"]) == 24 ** 3
    assert "empty_fraction" not in info
    hs.Show(volume, opacity=[[0, 0], [500, 0], [1000, 1]])
    fraction = hs.Info(volume)["empty_fraction"]
    assert abs(fraction - float((ball() <= 500).mean())) < 1e-9
    with pytest.raises(ValueError, match="bins"):
        hs.Info(volume, bins=0)


# ----------------------------------------------------------------------------- views, shows, presets
def test_bad_views():
    for size in [(-1, 10), (0, 0), (1.5, 2), (20000, 10), (float("nan"), 3), "big"]:
        with pytest.raises(ValueError, match="view size"):
            hs.CreateView(size=size)
    with pytest.raises(ValueError, match="background"):
        hs.CreateView(size=(8, 8), background=(0, 2, 0))
    with pytest.raises(ValueError, match="finite"):
        hs.CreateView(size=(8, 8), background=(0, float("nan"), 0))
    with pytest.raises(ValueError, match="unknown window backend 'wayland'"):
        hs.CreateView(size=(8, 8), window="wayland")


def test_show_and_bad_transfer_functions(files, view):
    volume = hs.OpenVolume(files[1]["vti"])
    assert hs.Presets() == ["ct-bone", "ct-soft-tissue", "mri", "label-map"]
    display = hs.Show(volume, preset="mri")
    opacity = display.Property.GetScalarOpacity()
    cases = [
        (dict(opacity=[[0, 0], [500, 0.5], [400, 1]]), "strictly increasing"),
        (dict(opacity=[[0, 0], [500, 1.5]]), r"in \[0, 1\]"),
        (dict(color=[[0, 0, 0, -1]]), r"r, g, b must be in \[0, 1\]"),
        (dict(opacity=[[0, float("nan")]]), "finite"),
        (dict(opacity=[[0, 0, 0]]), "must have 2 numbers"),
        (dict(opacity=[["a", 0]]), "must hold numbers"),
        (dict(preset="bone"), "unknown preset 'bone'"),
        (dict(preset="mri", opacity=[[0, 0]]), "a preset or points, not both"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            hs.SetTransferFunction(**{k: v for k, v in kwargs.items() if k != "preset"}) \
                if "preset" not in kwargs else display.SetTransferFunction(**kwargs)
        assert display.Property.GetScalarOpacity() is opacity  # unchanged
    for kwargs, message in [(dict(mapper="fast"), "unknown mapper 'fast'"),
                            (dict(slab_steps=0), "slab_steps"),
                            (dict(sample_distance=-1), "sample_distance must be > 0"),
                            (dict(sample_distance=float("inf")), "finite"),
                            (dict(blend_mode="max"), "unknown blend mode"),
                            (dict(opacity=[[1, 0], [0, 1]]), "strictly increasing")]:
        with pytest.raises(ValueError, match=message):
            hs.Show(volume, **kwargs)
        assert hs.GetDisplay(volume) is display  # the volume is still shown as it was
    # Fewer rays than pixels, kept when the sample distance changes; bad values change nothing.
    display.SetImageSampleDistance(2.5)
    assert display.Mapper.GetImageSampleDistance() == 2.5
    display.SetSampleDistance(1.5)
    assert display.Mapper.GetImageSampleDistance() == 2.5
    for bad, message in [(0.5, r"in \[1, 32\]"), (33, r"in \[1, 32\]"), ("x", "a number"),
                         (float("nan"), "finite")]:
        with pytest.raises(ValueError, match=message):
            display.SetImageSampleDistance(bad)
        assert display.Mapper.GetImageSampleDistance() == 2.5
    display.SetImageSampleDistance(1)
    for name in hs.Presets():
        hs.ApplyPreset(name)
    hs.SetTransferFunction(opacity=[[0, 0], [1000, 0.5]], color=[[0, 1, 0, 0], [1000, 1, 1, 0]])
    assert display.Property.GetScalarOpacity().GetValue(1000) == 0.5
    with pytest.raises(ValueError, match="not shown in this view"):
        hs.GetDisplay(hs.VolumeFromArray(np.zeros((2, 2, 2))), view)


# ----------------------------------------------------------------------------- camera
def test_camera_operations_and_bad_values(files, view):
    hs.Show(hs.OpenVolume(files[1]["vti"]), preset="mri")
    hs.ResetCamera()
    start = hs.GetCamera()
    assert start["view_up"] == [0.0, 0.0, 1.0] and start["position"][1] < start["focal_point"][1]
    hs.Azimuth(90)
    hs.Elevation(10)
    hs.Roll(5)
    hs.Zoom(1.5)
    hs.Dolly(1.2)
    moved = hs.GetCamera()
    assert moved["position"] != start["position"] and moved["view_angle"] < start["view_angle"]
    bad = [(hs.Azimuth, (float("nan"),), "finite"), (hs.Elevation, ("x",), "number"),
           (hs.Roll, (float("inf"),), "finite"), (hs.Zoom, (0,), "> 0"), (hs.Dolly, (-2,), "> 0"),
           (hs.SetCamera, ([float("nan"), 0, 0],), "finite"),
           (hs.SetCamera, ([1, 2],), "3 numbers")]
    for function, args, message in bad:
        with pytest.raises(ValueError, match=message):
            function(*args)
        assert hs.GetCamera() == moved
    with pytest.raises(ValueError, match="must differ from the focal point"):
        hs.SetCamera(position=moved["focal_point"])
    with pytest.raises(ValueError, match="parallel to the view direction"):
        hs.SetCamera(position=[0, 0, 0], focal_point=[0, 0, 1], view_up=[0, 0, 2])
    with pytest.raises(ValueError, match=r"view_angle must be in \(0, 180\)"):
        hs.SetCamera(view_angle=180)
    assert hs.GetCamera() == moved
    hs.ResetCamera()
    assert hs.GetCamera()["position"] == pytest.approx(start["position"])


def test_orbit_and_fly_through(files, view):
    hs.Show(hs.OpenVolume(files[1]["vti"]))
    before = hs.GetCamera()
    positions = [hs.GetCamera()["position"] for _ in hs.Orbit(4)]
    assert len(positions) == 4 and len(hs.Orbit(4)) == 4
    assert positions[0] == pytest.approx(before["position"])
    assert positions[2][1] > before["focal_point"][1]  # half way round: behind the volume
    assert hs.GetCamera() == before  # put back
    path = [[2, 12, 12], [12, 12, 12], [22, 12, 12]]
    seen = []
    for i in hs.FlyThrough(path, frames=5, look_ahead=2.0, view_angle=80):
        camera = hs.GetCamera()
        seen.append(camera["position"])
        assert camera["view_angle"] == 80
        assert camera["focal_point"][0] > camera["position"][0]  # looking ahead along +x
    assert [p[0] for p in seen] == pytest.approx([2, 7, 12, 17, 22])
    assert hs.GetCamera() == before
    for args, message in [(([[0, 0, 0]],), "at least 2 points"), (([[0, 0, 0], [0, 0, 0]],), "length 0"),
                          (([[0, 0, 0], [1, float("nan"), 0]],), "finite"), ((5,), "list of points")]:
        with pytest.raises(ValueError, match=message):
            hs.FlyThrough(*args)
    with pytest.raises(ValueError, match="frames"):
        hs.Orbit(0)
    with pytest.raises(ValueError, match="elevation"):
        hs.Orbit(4, elevation=90)
    with pytest.raises(ValueError, match="look_ahead"):
        hs.FlyThrough(path, look_ahead=-1)


# ----------------------------------------------------------------------------- screenshots
def test_screenshot_formats_and_statistics(files, view, tmp_path):
    hs.Show(hs.OpenVolume(files[1]["vti"]), preset="mri")
    stats = hs.SaveScreenshot(tmp_path / "a.png", statistics=tmp_path / "a.json")
    for key in ("mapper", "window", "gl_renderer", "width", "height", "frame_ms", "stages_ms",
                "rays", "hole_rays", "gpu_samples", "skipped_samples", "shader_features", "passes"):
        assert key in stats
    assert stats["mapper"] == "hybrid" and stats["rays"] > 0 and stats["width"] == SIZE
    assert json.loads((tmp_path / "a.json").read_text())["rays"] == stats["rays"]
    spec, pixels = read(tmp_path / "a.png")
    assert spec.nchannels == 4 and pixels[..., 3].max() > 0.5
    for name, channels in (("a.jpg", 3), ("a.gif", None), ("a.tif", 4), ("a.webp", None),
                           ("a.bmp", None), ("a.ppm", 3), ("a.hdr", 3)):
        hs.SaveScreenshot(tmp_path / name)
        spec, pixels = read(tmp_path / name)
        assert (spec.width, spec.height) == (SIZE, SIZE), name
        assert channels is None or spec.nchannels == channels, name
    hs.SaveScreenshot(tmp_path / "b.png", image_resolution=(40, 30))
    assert read(tmp_path / "b.png")[0].width == 40
    assert view.Size == [40, 30]


def test_float_screenshots_keep_alpha(tmp_path):
    """A constant volume seen along parallel rays through 15 units with exact alpha 0.001."""
    a = 1.0 - 0.999 ** (1.0 / 15.0)
    volume = hs.VolumeFromArray(np.ones((16, 16, 16), np.float32))
    for mapper in ("hybrid", "vtk-gpu", "vtk-cpu"):
        view = hs.CreateView(size=(32, 32))
        hs.Show(volume, mapper=mapper, opacity=[[0, a], [2, a]], color=[[0, 1, 1, 1], [2, 1, 1, 1]],
                sample_distance=0.5)
        hs.SetCamera(position=[7.5, 7.5, 100], focal_point=[7.5, 7.5, 7.5], view_up=[0, 1, 0],
                     parallel=True, parallel_scale=12)
        for ext in (".exr", ".tif"):
            path = tmp_path / (mapper + ext)
            hs.SaveScreenshot(path)
            spec, pixels = read(path)
            assert spec.format == oiio.TypeDesc("float")
            alpha = float(pixels[16, 16, 3])
            if mapper == "hybrid":
                assert abs(alpha - 0.001) < 2e-5, (mapper, ext, alpha)
            else:  # VTK's mappers: their own float value, not an 8-bit step of the window
                assert 0.0002 < alpha < 0.004 and abs(alpha * 255 - round(alpha * 255)) > 0.02, \
                    (mapper, ext, alpha)
        hs.SaveScreenshot(tmp_path / (mapper + ".png"))
        eight_bit = float(read(tmp_path / (mapper + ".png"))[1][16, 16, 3])
        assert min(abs(eight_bit), abs(eight_bit - 1.0 / 255)) < 1e-6  # 0.001 as 8 bits
        view.Close()


def test_failed_screenshots_write_nothing(files, view, tmp_path):
    hs.Show(hs.OpenVolume(files[1]["vti"]))
    cases = [(tmp_path / "a.psd", None, ValueError, 'no image format writes ".psd"'),
             (tmp_path / "noext", None, ValueError, "no extension"),
             (tmp_path / "missing" / "a.png", None, FileNotFoundError, "does not exist"),
             (tmp_path / "a.png", tmp_path / "a.png", ValueError, "two files"),
             (tmp_path / "a.png", tmp_path / "gone" / "a.json", FileNotFoundError, "does not exist"),
             (tmp_path / "c.png", None, ValueError, "view size")]
    for image, statistics, error, message in cases:
        kwargs = {"image_resolution": (0, 5)} if image.name == "c.png" else {}
        with pytest.raises(error, match=message):
            hs.SaveScreenshot(image, statistics=statistics, **kwargs)
        assert listing(tmp_path) == []
    unwritable = tmp_path / "ro"
    unwritable.mkdir()
    unwritable.chmod(0o500)
    try:
        if not os.access(unwritable, os.W_OK):  # root may write anyway
            with pytest.raises(PermissionError):
                hs.SaveScreenshot(unwritable / "a.png")
    finally:
        unwritable.chmod(0o700)
    hs.SaveScreenshot(tmp_path / "ok.png")  # the view still works
    assert listing(tmp_path) == ["ok.png", "ro"]


def test_render_needs_a_volume(tmp_path):
    view = hs.CreateView(size=(8, 8))
    with pytest.raises(ValueError, match="nothing is shown"):
        hs.Render()
    with pytest.raises(ValueError, match="nothing is shown"):
        hs.SaveScreenshot(tmp_path / "a.png")
    assert listing(tmp_path) == []
    view.Close()


# ----------------------------------------------------------------------------- batches
def test_batches_over_cameras(files, view, tmp_path):
    hs.Show(hs.OpenVolume(files[1]["vti"]), preset="mri")
    stream = io.StringIO()
    frames = list(hs.Progress(hs.Orbit(3), label="test", stream=stream))
    assert frames == [0, 1, 2] and "test [" in stream.getvalue() and "3/3 100%" in stream.getvalue()
    results = hs.SaveScreenshots(str(tmp_path / "f_%02d.exr"), hs.Orbit(3), progress=False,
                                 statistics=tmp_path / "frames.json")
    assert len(results) == 3
    assert listing(tmp_path) == ["f_00.exr", "f_01.exr", "f_02.exr", "frames.json"]
    assert len(json.loads((tmp_path / "frames.json").read_text())["frames"]) == 3
    hs.SaveAnimation(tmp_path / "orbit.gif", hs.Orbit(4), fps=5, progress=False)
    image = oiio.ImageInput.open(str(tmp_path / "orbit.gif"))
    count = 0
    while image.seek_subimage(count, 0):
        count += 1
    image.close()
    assert count == 4
    for pattern, message in [("f.png", "frame number format"), ("f_%s_%s.png", "one integer format"),
                             ("f_%d.psd", 'no image format writes ".psd"')]:
        with pytest.raises(ValueError, match=message):
            hs.SaveScreenshots(str(tmp_path / pattern), hs.Orbit(2), progress=False)
    with pytest.raises(ValueError, match="animation is written as .gif"):
        hs.SaveAnimation(tmp_path / "orbit.avi", hs.Orbit(2), progress=False)
    with pytest.raises(ValueError, match="fps"):
        hs.SaveAnimation(tmp_path / "b.gif", hs.Orbit(2), fps=float("nan"), progress=False)
    assert "orbit.avi" not in listing(tmp_path) and "b.gif" not in listing(tmp_path)


def test_batch_over_files(files, view, tmp_path):
    d, paths = files
    inputs = [paths["vti"], d / "gone.vti", paths["nii.gz"], d / "corrupt.vti"]
    with pytest.raises(hs.BatchError, match="2 of 4 inputs failed") as raised:
        hs.RenderFiles(inputs, str(tmp_path / "{index}_{stem}.png"), preset="mri", progress=False)
    results = raised.value.results
    assert [bool(r["output"]) for r in results] == [True, False, True, False]
    assert "volume file not found" in results[1]["error"] and "cannot read" in results[3]["error"]
    assert listing(tmp_path) == ["0_ball.png", "2_ball.png"]
    with pytest.raises(ValueError, match="same name"):
        hs.RenderFiles(inputs, str(tmp_path / "out.png"))
    with pytest.raises(ValueError, match="unknown preset"):
        hs.RenderFiles(inputs, str(tmp_path / "{stem}.png"), preset="lungs")
    with pytest.raises(ValueError, match="fields"):
        hs.RenderFiles(inputs, str(tmp_path / "{nope}.png"))
    ok = hs.RenderFiles([paths["mhd"]], str(tmp_path / "{stem}.jpg"), progress=False)
    assert ok[0]["error"] is None and os.path.exists(tmp_path / "ball.jpg")


def test_label_map_preset(tmp_path, view):
    labels = np.zeros((16, 16, 16), np.uint8)
    labels[4:12, 4:12, 4:8] = 1
    labels[4:12, 4:12, 8:12] = 2
    hs.Show(hs.VolumeFromArray(labels), preset="label-map")
    hs.SaveScreenshot(tmp_path / "labels.png")
    pixels = read(tmp_path / "labels.png")[1]
    assert pixels[..., 3].max() > 0.3 and pixels[..., :3].std() > 0.01


@pytest.mark.skipif(bool(os.environ.get("DISPLAY")), reason="there is an X display")
def test_interact_without_a_display(files, view):
    hs.Show(hs.OpenVolume(files[1]["vti"]))
    with pytest.raises(hs.HybridVRError, match="needs an X display.*xvfb-run"):
        hs.Interact(frames=1)
    with pytest.raises(ValueError, match="frames"):
        hs.Interact(frames=0)
    hs.Render()  # the view still renders headless
