"""Python tests of HybridVR::IOOIIO through the wrapping, checked independently with
OpenImageIO's own Python module (python3-openimageio)."""
import math
import os

import numpy as np
import pytest
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

import hybridvr
from hybridvr import testing

OpenImageIO = pytest.importorskip("OpenImageIO")

W, H = 8, 6


make_image = testing.image_from_array  # (H, W, C) array, row 0 = VTK's row 0 (bottom)


def to_numpy(image):
    dims = image.GetDimensions()
    scalars = image.GetPointData().GetScalars()
    return numpy_support.vtk_to_numpy(scalars).reshape(dims[1], dims[0], -1)


def pattern():
    """R grows with x, G with the VTK row (so the top row has G = 1), B/A vary too."""
    y, x = np.mgrid[0:H, 0:W]
    return np.stack([x / (W - 1), y / (H - 1), 0.25 + 0.01 * (x + y), 0.2 + 0.1 * y],
                    axis=-1).astype(np.float32)


def quantize8(values):
    values = np.asarray(values, dtype=np.float64)
    return np.floor(np.clip(values, 0.0, 1.0) * 255.0 + 0.5) / 255.0


def write(image, path, **attributes):
    writer = hybridvr.vtkOIIOImageWriter()
    writer.SetInputData(image)
    writer.SetFileName(str(path))
    for name, value in attributes.items():
        writer.SetAttribute(name.replace("__", ":"), value)
    ok = writer.Write()
    return ok, writer.GetErrorMessage()


def read_oiio(path):
    """(pixels as float, top row first, spec) with OpenImageIO, no alpha premultiplication."""
    config = OpenImageIO.ImageSpec()
    config.attribute("oiio:UnassociatedAlpha", 1)
    image_input = OpenImageIO.ImageInput.open(str(path), config)
    assert image_input, OpenImageIO.geterror()
    spec = image_input.spec()
    pixels = image_input.read_image(OpenImageIO.FLOAT)
    image_input.close()
    return np.asarray(pixels), spec


@pytest.fixture
def tmp(tmp_path):
    return tmp_path


def quiet(obj):
    """Swallows expected vtkErrorMacro output; returns the list of messages."""
    messages = []
    obj.AddObserver("ErrorEvent", lambda caller, event: messages.append(event))
    return messages


def test_png_checked_with_openimageio(tmp):
    source = pattern()
    path = tmp / "pattern.png"
    ok, message = write(make_image(source), path, hybridvr__mapper="hybrid",
                        hybridvr__frame_ms=12.5, hybridvr__samples=3)
    assert ok == 1, message
    pixels, spec = read_oiio(path)
    assert (spec.width, spec.height, spec.nchannels) == (W, H, 4)
    assert spec.format == OpenImageIO.UINT8
    assert list(spec.channelnames) == ["R", "G", "B", "A"]
    # File row 0 is the top of the view: VTK's last row.
    np.testing.assert_allclose(pixels, quantize8(source[::-1]), atol=1e-6)
    assert pixels[0, 0, 1] == pytest.approx(1.0)
    assert pixels[-1, 0, 1] == pytest.approx(0.0)
    assert spec.get_string_attribute("Software") == "hybridvr"
    assert spec.get_string_attribute("hybridvr:mapper") == "hybrid"
    assert spec.get_string_attribute("hybridvr:frame_ms") == "12.5"
    assert spec.get_string_attribute("hybridvr:samples") == "3"
    assert [p for p in os.listdir(tmp) if ".tmp-" in p] == []


@pytest.mark.parametrize("extension", [".exr", ".tif"])
def test_float_formats_keep_float32(tmp, extension):
    source = pattern()
    path = tmp / ("pattern" + extension)
    ok, message = write(make_image(source), path, hybridvr__camera="pos 1 2 3")
    assert ok == 1, message
    pixels, spec = read_oiio(path)
    assert spec.format == OpenImageIO.FLOAT
    np.testing.assert_array_equal(pixels, source[::-1])
    reader = hybridvr.vtkOIIOImageReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorMessage() == ""
    np.testing.assert_array_equal(to_numpy(reader.GetOutput()), source)
    assert reader.GetAttribute("hybridvr:camera") == "pos 1 2 3"
    assert reader.GetAttribute("Software") == "hybridvr"


def test_uchar_input_scaled(tmp):
    values = (np.arange(W * H * 3, dtype=np.int64) * 37 % 256).astype(np.uint8).reshape(H, W, 3)
    for extension in (".png", ".exr"):
        path = tmp / ("bytes" + extension)
        ok, message = write(make_image(values), path)
        assert ok == 1, message
        pixels, _ = read_oiio(path)
        np.testing.assert_allclose(pixels, values[::-1] / 255.0, atol=1e-7)


def test_writer_errors_leave_nothing(tmp):
    image = make_image(pattern())
    for name, phrase in [("x.xyz", "no OpenImageIO plugin writes"),
                         ("missing/x.png", "does not exist")]:
        writer = hybridvr.vtkOIIOImageWriter()
        messages = quiet(writer)
        writer.SetInputData(image)
        writer.SetFileName(str(tmp / name))
        assert writer.Write() == 0
        assert phrase in writer.GetErrorMessage()
        assert messages, "no vtkErrorMacro"
    writer = hybridvr.vtkOIIOImageWriter()
    quiet(writer)
    writer.SetInputData(make_image(np.zeros((H, W, 2), dtype=np.int32)))
    writer.SetFileName(str(tmp / "ints.png"))
    assert writer.Write() == 0 and "of type int" in writer.GetErrorMessage()
    writer.SetInputData(vtkImageData())
    assert writer.Write() == 0 and "empty" in writer.GetErrorMessage()
    assert os.listdir(tmp) == []


def test_reader_error():
    reader = hybridvr.vtkOIIOImageReader()
    messages = quiet(reader)
    reader.SetFileName("/nonexistent/baseline.png")
    reader.Update()
    assert "does not exist" in reader.GetErrorMessage()
    assert messages
    assert reader.GetOutput().GetNumberOfPoints() == 0


def test_known_metrics():
    reference = np.full((4, 4, 4), 0.5, dtype=np.float32)
    changed = reference.copy()
    changed[2, 1, 0] = 0.75
    changed[3, 3, 1] = 0.375
    metrics = testing.image_metrics(make_image(changed), make_image(reference))
    mse = 0.078125 / 64.0
    assert metrics["rmse"] == pytest.approx(math.sqrt(mse), abs=1e-15)
    assert metrics["max_abs_error"] == 0.25
    assert metrics["psnr"] == pytest.approx(-10.0 * math.log10(mse), abs=1e-12)
    assert metrics["channel_rmse"] == pytest.approx([0.0625, 0.03125, 0.0, 0.0], abs=1e-15)
    assert metrics["channel_max_abs_error"] == [0.25, 0.125, 0.0, 0.0]
    assert metrics["pixels_above_threshold"] == 2
    same = testing.image_metrics(make_image(reference), make_image(reference))
    assert same["rmse"] == 0.0 and math.isinf(same["psnr"])
    with pytest.raises(ValueError, match="5x4"):
        testing.image_metrics(make_image(np.zeros((4, 5, 4), np.float32)), make_image(reference))
    with pytest.raises(ValueError, match="channels"):
        testing.image_metrics(make_image(np.zeros((4, 4, 3), np.float32)), make_image(reference))


def test_file_metrics(tmp):
    a = np.full((4, 4, 3), 0.5, dtype=np.float32)
    b = a.copy()
    b[0, 0, 0] = 1.0
    write(make_image(a), tmp / "a.exr")
    write(make_image(b), tmp / "b.exr")
    metrics = testing.file_metrics(tmp / "a.exr", tmp / "b.exr")
    assert metrics["rmse"] == pytest.approx(math.sqrt(0.25 / 48.0), abs=1e-15)
    with pytest.raises(ValueError, match="does not exist"):
        testing.file_metrics(tmp / "a.exr", tmp / "nope.exr")
