"""vtkHybridReferenceIntegrator through the Python wrapping: a constant box has a closed form."""
import math

import pytest

vtk_np = pytest.importorskip("vtkmodules.util.numpy_support")
import numpy as np  # noqa: E402
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkCamera,
    vtkColorTransferFunction,
    vtkVolumeProperty,
)
from vtkmodules.vtkRenderingVolume import vtkVolumeMapper  # noqa: E402

hybridvr = pytest.importorskip("hybridvr")


def constant_box_scene(n=9, value=0.5, opacity=0.35, unit=1.5, color=(0.9, 0.5, 0.2)):
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    scalars = vtkFloatArray()
    scalars.SetNumberOfTuples(n ** 3)
    scalars.Fill(value)
    image.GetPointData().SetScalars(scalars)
    prop = vtkVolumeProperty()
    alpha = vtkPiecewiseFunction()
    alpha.AddPoint(0.0, opacity)
    alpha.AddPoint(1.0, opacity)
    rgb = vtkColorTransferFunction()
    rgb.AddRGBPoint(0.0, *color)
    rgb.AddRGBPoint(1.0, *color)
    prop.SetScalarOpacity(alpha)
    prop.SetColor(rgb)
    prop.SetScalarOpacityUnitDistance(unit)
    # Parallel camera along -z through the box: every ray has chord n - 1.
    camera = vtkCamera()
    center = (n - 1) / 2.0
    camera.SetPosition(center, center, 50.0)
    camera.SetFocalPoint(center, center, 0.0)
    camera.SetViewUp(0.0, 1.0, 0.0)
    camera.ParallelProjectionOn()
    camera.SetParallelScale(center * 0.5)
    camera.SetClippingRange(1.0, 100.0)
    return image, prop, camera


def render(integrator):
    assert integrator.Render() == 1
    out = integrator.GetOutput()
    w, h, _ = out.GetDimensions()
    array = vtk_np.vtk_to_numpy(out.GetPointData().GetScalars())
    return array.reshape(h, w, 4)


def test_constant_box_exact():
    n, opacity, unit, color, bg = 9, 0.35, 1.5, (0.9, 0.5, 0.2), (0.1, 0.2, 0.3)
    image, prop, camera = constant_box_scene(n, 0.5, opacity, unit, color)
    ri = hybridvr.vtkHybridReferenceIntegrator()
    ri.SetInputData(image)
    ri.SetVolumeProperty(prop)
    ri.SetCamera(camera)
    ri.SetSize(16, 12)
    ri.SetBackground(*bg)
    ri.SetOutputScalarTypeToDouble()
    rgba = render(ri)
    length = n - 1
    a_total = -math.expm1(math.log1p(-opacity) * length / unit)
    expected = [c * a_total + (1.0 - a_total) * b for c, b in zip(color, bg)] + [a_total]
    assert np.allclose(rgba, np.array(expected), atol=1e-12, rtol=0.0)
    assert ri.GetNumberOfRays() == 16 * 12
    assert ri.GetMaxEstimatedError() <= ri.GetTolerance()
    assert ri.GetRenderTimeMs() >= 0.0


def test_float_output_fixed_step_and_mip():
    image, prop, camera = constant_box_scene()
    ri = hybridvr.vtkHybridReferenceIntegrator()
    ri.SetInputData(image)
    ri.SetVolumeProperty(prop)
    ri.SetCamera(camera)
    ri.SetSize(8, 8)
    exact = render(ri)
    assert ri.GetOutput().GetPointData().GetScalars().GetDataTypeAsString() == "float"
    ri.SetFixedStep(0.5)  # 16 samples of step 0.5 cover the chord of 8 exactly
    assert np.allclose(render(ri), exact, atol=1e-6)
    ri.SetFixedStep(0.0)
    ri.SetBlendMode(vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND)
    mip = render(ri)
    assert np.allclose(mip[..., 3], 0.35, atol=1e-6)


def test_bad_input_is_refused():
    ri = hybridvr.vtkHybridReferenceIntegrator()
    ri.GlobalWarningDisplayOff()
    assert ri.Render() == 0
    assert ri.GetOutput().GetNumberOfPoints() == 0


def test_matches_vtk_gpu_mapper():
    """Same scene through vtkGPUVolumeRayCastMapper (small sample distance): the images agree
    to 8-bit quantization and the silhouettes pixel for pixel (up to edge pixels)."""
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkVolume, vtkWindowToImageFilter
    from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper

    n = 24
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    image.SetSpacing(1.0, 1.2, 0.9)
    image.SetOrigin(-3.0, 2.0, 1.0)
    i = np.arange(n)
    z, y, x = np.meshgrid(i, i, i, indexing="ij")
    image.GetPointData().SetScalars(
        vtk_np.numpy_to_vtk((x / (n - 1.0)).astype(np.float32).ravel(), deep=1))
    prop = vtkVolumeProperty()
    alpha = vtkPiecewiseFunction()
    alpha.AddPoint(0.0, 0.05)
    alpha.AddPoint(1.0, 0.4)
    rgb = vtkColorTransferFunction()
    rgb.AddRGBPoint(0.0, 1.0, 0.2, 0.0)
    rgb.AddRGBPoint(1.0, 0.0, 0.4, 1.0)
    prop.SetScalarOpacity(alpha)
    prop.SetColor(rgb)
    prop.SetScalarOpacityUnitDistance(3.0)
    prop.SetInterpolationTypeToLinear()
    w, h = 96, 80
    # A headless window (EGL, or GLX where a display answers), as the C++ tests use.
    window = hybridvr.vtkHybridRenderWindowFactory.CreateRenderWindow("auto")
    if window is None:
        pytest.skip("no headless OpenGL window: "
                    + hybridvr.vtkHybridRenderWindowFactory.GetLastError())
    window.SetSize(w, h)
    renderer = vtkRenderer()
    renderer.SetBackground(0.1, 0.2, 0.3)
    window.AddRenderer(renderer)
    mapper = vtkGPUVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(0.05)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    volume.RotateZ(20.0)
    volume.SetPosition(1.0, 0.0, 0.0)
    renderer.AddVolume(volume)
    camera = renderer.GetActiveCamera()
    camera.SetPosition(40.0, -30.0, 35.0)
    camera.SetFocalPoint(8.0, 12.0, 10.0)
    camera.SetViewUp(0.0, 0.0, 1.0)
    camera.SetViewAngle(35.0)
    renderer.ResetCameraClippingRange()
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGBA()
    grab.Update()
    gpu = vtk_np.vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4) / 255.0

    ri = hybridvr.vtkHybridReferenceIntegrator()
    assert ri.RenderFromVolume(renderer, volume, w, h) == 1
    ref = vtk_np.vtk_to_numpy(ri.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4)
    diff = np.abs(gpu[..., :3] - ref[..., :3]).max(axis=2)
    covered = np.abs(gpu[..., :3] - np.array([0.1, 0.2, 0.3])).max(axis=2) > 2.0 / 255.0
    hit = ref[..., 3] > 2.0 / 255.0
    assert covered.sum() > 1000
    assert diff.mean() < 0.005, diff.mean()
    assert np.percentile(diff, 99) < 0.02
    assert (covered != hit).sum() < 0.02 * covered.sum()
