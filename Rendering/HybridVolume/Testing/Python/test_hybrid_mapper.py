"""The hybrid mapper from Python: the VTK pipeline switch is one line, statistics are a dict."""
import json

import pytest
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkRenderer, vtkVolume, vtkVolumeProperty
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
from vtkmodules.vtkCommonCore import vtkFloatArray
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource

import hybridvr


def render(mapper):
    window = hybridvr.vtkHybridRenderWindowFactory.CreateRenderWindow(None)
    if window is None:
        pytest.skip("no headless OpenGL window: " + hybridvr.vtkHybridRenderWindowFactory.GetLastError())
    source = vtkRTAnalyticSource()
    source.SetWholeExtent(-15, 15, -15, 15, -15, 15)
    mapper.SetInputConnection(source.GetOutputPort())
    color = vtkColorTransferFunction()
    color.AddRGBPoint(40, 0.1, 0.2, 1.0)
    color.AddRGBPoint(280, 1.0, 0.8, 0.3)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(40, 0.0)
    opacity.AddPoint(150, 0.0)
    opacity.AddPoint(280, 0.6)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackgroundAlpha(0.0)
    window.SetSize(64, 64)
    window.SetMultiSamples(0)
    window.SetAlphaBitPlanes(1)
    window.AddRenderer(ren)
    ren.ResetCamera()
    window.Render()
    window.Render()
    pixels = vtkFloatArray()
    window.GetRGBAPixelData(0, 0, 63, 63, 0, pixels)
    values = [pixels.GetValue(i) for i in range(pixels.GetNumberOfValues())]
    window.Finalize()
    return values


def rmse(a, b):
    return (sum((x - y) ** 2 for x, y in zip(a, b)) / len(a)) ** 0.5


def test_drop_in_replacement_and_statistics():
    hybrid = hybridvr.vtkHybridVolumeRayCastMapper()
    hybrid.SetSampleDistance(0.5)
    hybrid.SetSlabSteps(8)
    gpu = vtkOpenGLGPUVolumeRayCastMapper()
    gpu.AutoAdjustSampleDistancesOff()
    gpu.SetSampleDistance(0.5)
    a = render(gpu)
    b = render(hybrid)
    coverage = sum(1 for v in b[3::4] if v > 0.02) / (len(b) / 4)
    assert coverage > 0.05, "blank image"
    assert rmse(a, b) < 0.01
    stats = hybridvr.frame_statistics(hybrid)
    assert stats == json.loads(hybrid.GetFrameStatisticsJSON())
    for key in ("frame_ms", "stages_ms", "rays", "hole_rays", "gpu_samples", "skipped_samples",
                "shader_features", "passes"):
        assert key in stats
    assert stats["rays"] > 0 and stats["gpu_samples"] > 0
    # Every packet that meets non-empty space has a span of it.
    assert stats["spans"] >= stats["packets"] > 0
    assert "slab" in stats["passes"]
    assert "shading" not in stats["shader_features"]
    assert hybrid.GetNumberOfRays() == stats["rays"]


def test_settings_and_defaults():
    m = hybridvr.vtkHybridVolumeRayCastMapper()
    assert m.GetSlabSteps() == 128 and m.GetTileSize() == 64
    assert m.GetHoleFillMode() == m.HOLE_FILL_PIXELS
    m.SetSlabSteps(0)
    assert m.GetSlabSteps() == 1  # clamped
    m.SetHoleFillModeToPoints()
    assert m.GetHoleFillMode() == m.HOLE_FILL_POINTS
    assert "SlabSteps: 1" in str(m)


def test_image_sample_distance():
    """A ray every 2 pixels from Python: a 32x32 ray grid for the 64x64 window, the image close
    to the one with a ray per pixel, and the setting clamped and printed."""
    m = hybridvr.vtkHybridVolumeRayCastMapper()
    assert m.GetImageSampleDistance() == 1.0
    m.SetImageSampleDistance(0.25)
    assert m.GetImageSampleDistance() == 1.0  # clamped to [1, 32]
    m.SetSampleDistance(0.5)
    full = render(m)
    m.SetImageSampleDistance(2.0)
    assert "ImageSampleDistance: 2" in str(m)
    half = render(m)
    stats = hybridvr.frame_statistics(m)
    assert (stats["width"], stats["ray_width"], stats["ray_height"]) == (64, 32, 32)
    assert "image_upsampling" in stats["shader_features"] and "composite" in stats["passes"]
    assert 0.0 < rmse(full, half) < 0.03


def test_cpu_compositing():
    """CPUCompositing from Python: with a ray every 2 pixels the CPU composites the rays (the
    statistics say so), and the image is the slab pass's."""
    gpu = hybridvr.vtkHybridVolumeRayCastMapper()
    assert gpu.GetCPUCompositing() == hybridvr.vtkHybridVolumeRayCastMapper.CPU_COMPOSITING_AUTOMATIC
    gpu.SetCPUCompositingToOff()
    cpu = hybridvr.vtkHybridVolumeRayCastMapper()
    cpu.SetCPUCompositingToAlways()
    assert "CPUCompositing: Always" in str(cpu)
    for m in (gpu, cpu):
        m.SetSampleDistance(1.0)
        m.SetImageSampleDistance(2.0)
    a = render(gpu)
    b = render(cpu)
    stats = hybridvr.frame_statistics(cpu)
    assert "cpu_compositing" in stats["passes"] and "slab" not in stats["passes"]
    assert stats["cpu_samples"] > 0 and stats["stages"]["cpu_compositing"]["ran"]
    assert "slab" in hybridvr.frame_statistics(gpu)["passes"]
    coverage = sum(1 for v in b[3::4] if v > 0.02) / (len(b) / 4)
    assert coverage > 0.05, "blank image"
    assert max(abs(x - y) for x, y in zip(a, b)) < 1.5 / 255.0
