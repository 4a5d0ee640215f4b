"""The wrapped classes of HybridVR::RenderingTools from Python: what a script gets for good and
for bad input (one-line messages, nothing changed, the object usable afterwards)."""
import os

import numpy as np
import pytest

import hybridvr
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkRenderingCore import vtkVolumeProperty


def image(values, components=1):
    data = vtkImageData()
    data.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    array = numpy_support.numpy_to_vtk(values.reshape(-1, components) if components > 1
                                       else values.ravel(), deep=True)
    data.GetPointData().SetScalars(array)
    return data


def test_transfer_function():
    tf = hybridvr.vtkHybridTransferFunction()
    prop = vtkVolumeProperty()
    before = prop.GetScalarOpacity()
    tf.AddOpacityPoint(10, 0.5)
    tf.AddOpacityPoint(5, 0.5)
    assert tf.Apply(prop) == 0
    assert "scalars must be strictly increasing" in tf.GetErrorMessage()
    assert prop.GetScalarOpacity() is before
    tf.RemoveAllPoints()
    tf.AddColorPoint(0, 2.0, 0, 0)
    assert tf.Check() == 0 and "r, g, b must be in [0, 1]" in tf.GetErrorMessage()
    tf.RemoveAllPoints()
    tf.AddOpacityPoint(float("nan"), 0.5)
    assert tf.Check() == 0 and "finite" in tf.GetErrorMessage()
    assert tf.SetPreset("bone", 0, 1) == 0 and "choose one of ct-bone" in tf.GetErrorMessage()
    # Usable afterwards.
    assert tf.SetPreset("CT bone", 0, 1) == 1 and tf.Apply(prop) == 1
    assert tf.GetPresetName() == "ct-bone"
    point = [0.0, 0.0]
    tf.GetOpacityPoint(0, point)
    assert point == [-3024.0, 0.0]


def test_volume_statistics():
    stats = hybridvr.vtkHybridVolumeStatistics()
    assert stats.Update() == 0 and stats.GetErrorMessage() == "no volume given (SetInputData)"
    stats.SetInputData(image(np.zeros((2, 2, 2, 3), np.float32), components=3))
    assert stats.Update() == 0 and "3 components" in stats.GetErrorMessage()
    stats.SetInputData(image(np.arange(27, dtype=np.int16).reshape(3, 3, 3)))
    stats.SetNumberOfBins(-1)
    assert stats.Update() == 0 and "bins" in stats.GetErrorMessage()
    stats.SetNumberOfBins(3)
    assert stats.Update() == 1
    assert (stats.GetMinimum(), stats.GetMaximum(), stats.GetPercentile(50)) == (0, 26, 13)
    assert [stats.GetHistogramCount(b) for b in range(3)] == [9, 9, 9]
    assert stats.ComputeEmptyFraction(None) == -1.0


def test_image_formats():
    formats = hybridvr.vtkHybridImageFormats
    assert formats.CheckImageFileName("a.png") == ""
    assert formats.CheckImageFileName("a.jpg") == ""
    assert 'no image format writes ".psd"' in formats.CheckImageFileName("a.psd")
    assert formats.KeepsFloat("a.exr") and not formats.KeepsFloat("a.png")
    assert formats.CheckAnimationFileName("a.gif") == ""
    assert ".gif (OpenImageIO) or .mp4" in formats.CheckAnimationFileName("a.png")


def test_animation_writer(tmp_path):
    writer = hybridvr.vtkHybridAnimationWriter()
    writer.SetFileName(str(tmp_path / "a.gif"))
    assert writer.Write() == 0 and "no frames" in writer.GetErrorMessage()
    frame = image(np.random.rand(1, 8, 8, 4).astype(np.float32), components=4)
    assert writer.AddFrame(frame) == 1
    assert writer.AddFrame(image(np.random.rand(1, 9, 8, 4).astype(np.float32), 4)) == 0
    assert "the first was 8x8" in writer.GetErrorMessage()
    writer.SetFileName(str(tmp_path / "no" / "a.gif"))
    assert writer.Write() == 0 and "does not exist" in writer.GetErrorMessage()
    writer.SetFileName(str(tmp_path / "a.gif"))
    assert writer.Write() == 1 and os.path.getsize(tmp_path / "a.gif") > 0
    assert sorted(os.listdir(tmp_path)) == ["a.gif"]


def test_float_capture():
    capture = hybridvr.vtkHybridFloatCapture()
    assert capture.Capture() == 0
    assert capture.GetErrorMessage() == "no renderer to capture (SetRenderer)"
    assert capture.GetOutput().GetNumberOfPoints() == 0
