"""The headless window from Python: the factory creates an EGL window, it renders, numpy reads it."""
import os

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

from hybridvr import vtkHybridEGLRenderWindow, vtkHybridRenderWindowFactory as Factory

BACKGROUND = (0.2, 0.4, 0.6)


def _egl_window():
    window = Factory.CreateRenderWindow("egl")
    if window is None:
        pytest.skip("no EGL backend works here: " + Factory.GetLastError())
    return window


def _scene():
    points = vtkPoints()
    for x, y in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):
        points.InsertNextPoint(x, y, 0.0)
    polys = vtkCellArray()
    polys.InsertNextCell(4, (0, 1, 2, 3))
    square = vtkPolyData()
    square.SetPoints(points)
    square.SetPolys(polys)
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(square)
    actor = vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(1.0, 0.0, 0.0)
    actor.GetProperty().SetLighting(False)
    renderer = vtkRenderer()
    renderer.AddActor(actor)
    renderer.SetBackground(*BACKGROUND)
    renderer.SetBackgroundAlpha(1.0)
    camera = renderer.GetActiveCamera()
    camera.ParallelProjectionOn()
    camera.SetPosition(0.0, 0.0, 5.0)
    camera.SetFocalPoint(0.0, 0.0, 0.0)
    camera.SetViewUp(0.0, 1.0, 0.0)
    camera.SetParallelScale(1.0)
    camera.SetClippingRange(1.0, 10.0)
    return renderer


def _read_rgba(window):
    width, height = window.GetSize()
    data = vtkFloatArray()
    assert window.GetRGBAPixelData(0, 0, width - 1, height - 1, 0, data) == 1
    return vtk_to_numpy(data).reshape(height, width, 4).copy()


def test_factory_egl_window_renders():
    window = _egl_window()
    assert Factory.GetLastBackend() == "egl"
    assert Factory.GetLastBackendName() in ("egl-device", "egl-surfaceless")
    assert Factory.GetLastError() == ""
    assert Factory.GetLastRenderer() != ""
    assert window.GetReferenceCount() == 1
    assert not window.GetShowWindow() and window.GetUseOffScreenBuffers()

    renderer = _scene()
    window.AddRenderer(renderer)
    window.SetSize(64, 48)
    window.Render()
    image = _read_rgba(window)
    assert image.shape == (48, 64, 4)
    np.testing.assert_allclose(image[24, 32], (1.0, 0.0, 0.0, 1.0), atol=2 / 255)
    np.testing.assert_allclose(image[1, 1], BACKGROUND + (1.0,), atol=2 / 255)
    red = np.count_nonzero((image[..., 0] > 0.9) & (image[..., 1] < 0.1))
    assert 0.85 * 24 * 24 <= red <= 1.15 * 24 * 24 + 4 * 24

    # Resize, finalize, render again.
    window.SetSize(40, 40)
    window.Render()
    assert _read_rgba(window).shape == (40, 40, 4)
    window.Finalize()
    window.Render()
    image = _read_rgba(window)
    np.testing.assert_allclose(image[20, 20], (1.0, 0.0, 0.0, 1.0), atol=2 / 255)
    assert "OpenGL renderer string" in window.ReportCapabilities()


def test_egl_window_directly():
    window = vtkHybridEGLRenderWindow()
    window.SetPlatform(vtkHybridEGLRenderWindow.Auto)
    assert window.GetPlatformAsString() == "auto"
    window.Initialize()
    if not window.HasValidContext():
        pytest.skip("no EGL platform works here: " + window.GetInitializationError())
    assert window.GetActivePlatformAsString() in ("device", "surfaceless")
    assert window.GetActiveDeviceDescription() != ""
    window.Finalize()
    assert not window.HasValidContext()
    assert window.GetActivePlatformAsString() == "none"


def test_factory_errors():
    assert Factory.CreateRenderWindow("vulkan") is None
    assert "unknown window backend 'vulkan'" in Factory.GetLastError()
    assert Factory.GetLastBackend() == ""
    window = Factory.CreateRenderWindow("osmesa")
    if window is None:
        assert "osmesa: " in Factory.GetLastError()
    assert Factory.IsBackendName("egl-surfaceless")
    assert not Factory.IsBackendName("vulkan")


def test_factory_environment(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.setenv("HYBRIDVR_WINDOW", "egl")
    window = Factory.CreateRenderWindow(None)
    if window is None:
        pytest.skip("no EGL backend works here: " + Factory.GetLastError())
    assert Factory.GetLastBackend() == "egl"
    monkeypatch.setenv("HYBRIDVR_WINDOW", "nonsense")
    assert Factory.CreateRenderWindow("") is None
    assert "HYBRIDVR_WINDOW" in Factory.GetLastError()
    monkeypatch.setenv("HYBRIDVR_EGL_DEVICE", "abc")
    assert Factory.CreateRenderWindow("egl-device") is None
    assert "HYBRIDVR_EGL_DEVICE='abc'" in Factory.GetLastError()
