"""hybridvr.simple: short scripts that render volumes, in the style of paraview.simple.

    from hybridvr.simple import *

    head = OpenVolume("head.nii.gz")   # .vti .mhd .mha .nii .nii.gz .nrrd .nhdr .vtk, a DICOM folder
    Show(head, preset="mri")           # or opacity=[[s, a], ...], color=[[s, r, g, b], ...]
    ResetCamera()
    Azimuth(30)
    Elevation(15)
    stats = SaveScreenshot("head.png", statistics="head.json")   # any format OpenImageIO writes

    for i in Progress(Orbit(36), label="orbit"):                 # a batch over camera positions
        SaveScreenshot("orbit_%03d.exr" % i)                     # .exr/.tif/.hdr/.fits keep float
    SaveAnimation("orbit.gif", Orbit(36))                         # or .mp4 where ffmpeg is installed
    RenderFiles(["a.nii.gz", "b.nii.gz"], "{stem}.png", preset="mri")   # a batch over files

Everything renders headless (vtkHybridRenderWindowFactory: GLX where an X display answers,
else EGL; $HYBRIDVR_WINDOW or CreateView(window=...) pick one); Interact() opens a window on
the screen where there is one. There is one active view (GetActiveView()) and one active
volume (the last opened or shown); the functions act on them unless given others.

Defaults: a 512 x 512 view on a black background; the hybrid mapper
(vtkHybridVolumeRayCastMapper) with a sample distance of half the smallest voxel spacing and
32 slab steps; the scene file's default transfer function (a gray ramp, opacity 0 at the data
minimum to 1 at the maximum) until a preset or points are given; the scene file's default camera
(looking at the center from -y, z up, the whole volume in view).

Bad input raises at once, with one line that says what is wrong and what to do, and changes
nothing: ValueError (a number that is not finite, a size that is not positive, unsorted or
out-of-range transfer-function points, an unknown preset, mapper or image format),
FileNotFoundError (a volume that does not exist), HybridVRError (a volume that cannot be read,
no OpenGL window, a failed frame or file). A failed SaveScreenshot() or SaveAnimation() writes no
file (they write hidden temporary files and rename them at the end).
"""
import json
import math
import os
import sys
import time

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL factories)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkVolume,
                                         vtkVolumeProperty)

from . import hybridvrIOOIIO as _io
from . import hybridvrRenderingHeadless as _headless
from . import hybridvrRenderingScene as _scene
from . import hybridvrRenderingTools as _tools

__all__ = [
    "HybridVRError", "BatchError", "Volume", "View", "Display", "CameraPath",
    "OpenVolume", "VolumeFromArray", "Show", "Hide", "Info",
    "CreateView", "GetActiveView", "SetActiveView", "GetActiveVolume", "GetDisplay",
    "SetViewSize", "SetBackground", "Presets", "ApplyPreset", "SetTransferFunction",
    "ResetCamera", "Azimuth", "Elevation", "Roll", "Zoom", "Dolly", "SetCamera", "GetCamera",
    "Orbit", "FlyThrough", "Render", "SaveScreenshot", "SaveScreenshots", "SaveAnimation",
    "RenderFiles", "Progress", "Interact", "SetVerbose",
]

MAPPERS = ("hybrid", "vtk-gpu", "vtk-cpu")
BLEND_MODES = {"composite": 0, "mip": 1, "minip": 2, "average": 3, "additive": 4}
MAX_VIEW_SIZE = 16384


class HybridVRError(RuntimeError):
    """A volume that cannot be read, no OpenGL window, a frame or a file that failed."""


class BatchError(HybridVRError):
    """Some inputs of RenderFiles() failed; .results lists every input with its output or error."""

    def __init__(self, results):
        failed = [r for r in results if r["error"]]
        lines = ["%s: %s" % (r["input"], r["error"]) for r in failed]
        super().__init__("%d of %d inputs failed: %s" % (len(failed), len(results), "; ".join(lines)))
        self.results = results


# ----------------------------------------------------------------------------- VTK's messages
_state = {"view": None, "volume": None, "verbose": False}


def SetVerbose(verbose=True):
    """Let VTK's own messages through to stderr (default: they are collected, and an error
    becomes the exception's message)."""
    _state["verbose"] = bool(verbose)


class _Messages:
    """VTK's messages collected (a vtkHybridOutputWindow) while the layer works."""

    def __enter__(self):
        self.window = _scene.vtkHybridOutputWindow()
        self.window.SetVerbose(_state["verbose"])
        self.previous = vtkOutputWindow.GetInstance()
        self.verbosity = vtkLogger.GetCurrentVerbosityCutoff()
        self.window.Install()
        return self.window

    def __exit__(self, *exc):
        vtkOutputWindow.SetInstance(self.previous)
        vtkLogger.SetStderrVerbosity(self.verbosity)
        return False


# ----------------------------------------------------------------------------- checks
def _finite(name, value):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError("%s must be a number, got %r" % (name, value)) from None
    if not math.isfinite(number):
        raise ValueError("%s must be a finite number, got %r" % (name, value))
    return number


def _positive(name, value):
    number = _finite(name, value)
    if number <= 0:
        raise ValueError("%s must be > 0, got %r" % (name, value))
    return number


def _vector(name, value, n=3):
    try:
        items = list(value)
    except TypeError:
        raise ValueError("%s must be %d numbers, got %r" % (name, n, value)) from None
    if len(items) != n:
        raise ValueError("%s must be %d numbers, got %r" % (name, n, value))
    return [_finite("%s[%d]" % (name, i), v) for i, v in enumerate(items)]


def _size(value):
    items = _vector("the view size", value, 2)
    for v in items:
        if v != int(v) or not 1 <= v <= MAX_VIEW_SIZE:
            raise ValueError("the view size must be two integers in [1, %d], got %r"
                             % (MAX_VIEW_SIZE, value))
    return [int(v) for v in items]


def _mapper_name(name):
    if name not in MAPPERS:
        raise ValueError("unknown mapper %r; choose one of %s" % (name, ", ".join(MAPPERS)))
    return name


# ----------------------------------------------------------------------------- volumes
class Volume:
    """A volume as the mappers see it: one-component point scalars (the file's rescaling
    applied), and the volume matrix of the file's direction, if any."""

    def __init__(self, image, matrix=None, file_name=""):
        self.Image = image
        self.Matrix = matrix
        self.FileName = file_name
        self._statistics = None

    def __repr__(self):
        return "Volume(%r, dimensions=%s)" % (self.FileName or "array", self.Dimensions)

    @property
    def Dimensions(self):
        return list(self.Image.GetDimensions())

    @property
    def Spacing(self):
        return list(self.Image.GetSpacing())

    @property
    def Origin(self):
        return list(self.Image.GetOrigin())

    @property
    def Bounds(self):
        return list(self.Image.GetBounds())

    @property
    def Range(self):
        stats = self.Statistics()
        return [stats.GetMinimum(), stats.GetMaximum()]

    def Statistics(self, bins=16):
        """The vtkHybridVolumeStatistics of the volume (computed once per bin count)."""
        if self._statistics is None or self._statistics.GetNumberOfBins() != bins:
            stats = _tools.vtkHybridVolumeStatistics()
            stats.SetInputData(self.Image)
            stats.SetNumberOfBins(int(bins))
            if not stats.Update():
                raise HybridVRError("%s: %s" % (self.FileName or "volume", stats.GetErrorMessage()))
            self._statistics = stats
        return self._statistics


def OpenVolume(filename, array=None):
    """Read a volume in any format a scene file takes (.vti, .mhd, .mha, .nii, .nii.gz, .nrrd,
    .nhdr, .vtk structured points, or a folder holding one DICOM series); `array` picks a point
    array (default: the active scalars). It becomes the active volume."""
    if not isinstance(filename, (str, os.PathLike)) or not str(filename):
        raise ValueError("OpenVolume needs a file name, got %r" % (filename,))
    path = os.path.abspath(os.fspath(filename))
    if not os.path.exists(path):
        raise FileNotFoundError("volume file not found: %s" % path)
    if array is not None and not isinstance(array, str):
        raise ValueError("array must be the name of a point array, got %r" % (array,))
    scene = _scene.vtkHybridScene()
    text = json.dumps({"volume": {"file": path, "array": array}})
    with _Messages():
        ok = scene.LoadString(text, None)
    if not ok:
        message = scene.GetErrorMessage()
        message = message[len("scene: "):] if message.startswith("scene: ") else message
        if message.startswith("unsupported volume format"):
            raise ValueError(message)
        raise HybridVRError(message)
    volume = Volume(scene.GetVolumeData(), scene.GetVolumeMatrix(), path)
    _state["volume"] = volume
    return volume


def VolumeFromArray(array, spacing=(1.0, 1.0, 1.0), origin=(0.0, 0.0, 0.0), name="scalars"):
    """A volume of a 3D numpy array indexed [z, y, x] (C order: x varies fastest, as VTK's
    voxels), with the voxel spacing and origin given. It becomes the active volume."""
    import numpy as np
    from vtkmodules.util import numpy_support

    values = np.asarray(array)
    if values.ndim != 3 or min(values.shape) < 1:
        raise ValueError("VolumeFromArray needs a 3D array, got shape %s" % (values.shape,))
    if values.dtype.kind not in "iuf":
        raise ValueError("VolumeFromArray needs numbers, got dtype %s" % values.dtype)
    spacing = _vector("spacing", spacing)
    if min(spacing) <= 0:
        raise ValueError("spacing must be > 0, got %r" % (spacing,))
    image = vtkImageData()
    image.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    image.SetSpacing(spacing)
    image.SetOrigin(_vector("origin", origin))
    scalars = numpy_support.numpy_to_vtk(np.ascontiguousarray(values).ravel(order="C"), deep=True)
    scalars.SetName(str(name))
    image.GetPointData().SetScalars(scalars)
    volume = Volume(image)
    _state["volume"] = volume
    return volume


def GetActiveVolume():
    """The volume last opened or shown, or None."""
    return _state["volume"]


def _volume(volume):
    volume = volume if volume is not None else _state["volume"]
    if volume is None:
        raise ValueError("no volume: open one first (OpenVolume)")
    if not isinstance(volume, Volume):
        raise ValueError("expected a Volume (from OpenVolume or VolumeFromArray), got %r" % (volume,))
    return volume


def Info(volume=None, bins=16):
    """What a volume is, as a dict: dimensions, spacing, origin, bounds, scalar type, range,
    mean, percentiles, histogram, and the empty fraction (voxels of opacity 0) under the
    transfer function it is shown with in the active view, if it is shown."""
    volume = _volume(volume)
    if not isinstance(bins, int) or not 1 <= bins <= 65536:
        raise ValueError("bins must be an integer in [1, 65536], got %r" % (bins,))
    stats = volume.Statistics(bins)
    info = {
        "file": volume.FileName, "dimensions": volume.Dimensions, "spacing": volume.Spacing,
        "origin": volume.Origin, "bounds": volume.Bounds, "type": stats.GetScalarTypeName(),
        "array": stats.GetArrayName(), "voxels": stats.GetNumberOfVoxels(),
        "non_finite_voxels": stats.GetNumberOfNonFiniteVoxels(),
        "range": [stats.GetMinimum(), stats.GetMaximum()], "mean": stats.GetMean(),
        "standard_deviation": stats.GetStandardDeviation(),
        "percentiles": {p: stats.GetPercentile(p) for p in (1, 5, 25, 50, 75, 95, 99)},
        "histogram": [{"low": stats.GetHistogramBinLow(b), "high": stats.GetHistogramBinHigh(b),
                       "count": stats.GetHistogramCount(b)}
                      for b in range(stats.GetNumberOfHistogramBins())],
    }
    view = _state["view"]
    display = view._displays.get(id(volume)) if view is not None else None
    if display is not None:
        info["empty_fraction"] = stats.ComputeEmptyFraction(display.Property.GetScalarOpacity())
    return info


# ----------------------------------------------------------------------------- transfer functions
def Presets():
    """The transfer-function presets: ct-bone, ct-soft-tissue, mri, label-map."""
    return [name.strip() for name in _tools.vtkHybridTransferFunction.GetPresetNames().split(",")]


def _points(name, points, width):
    if points is None:
        return []
    try:
        rows = [list(p) for p in points]
    except TypeError:
        raise ValueError("%s must be a list of points [[scalar, ...], ...], got %r"
                         % (name, points)) from None
    for i, row in enumerate(rows):
        if len(row) != width:
            raise ValueError("%s point %d must have %d numbers, got %r" % (name, i + 1, width, row))
        for v in row:
            try:
                float(v)
            except (TypeError, ValueError):
                raise ValueError("%s point %d must hold numbers, got %r" % (name, i + 1, row)) from None
    return rows


def _transfer_function(color=None, opacity=None, preset=None, volume=None, interpolation=None):
    """A checked vtkHybridTransferFunction (ValueError with its message otherwise)."""
    tf = _tools.vtkHybridTransferFunction()
    if preset is not None:
        if color is not None or opacity is not None:
            raise ValueError("give a preset or points, not both")
        if not _tools.vtkHybridTransferFunction.IsPresetName(str(preset)):
            raise ValueError("unknown preset %r; choose one of %s" % (preset, ", ".join(Presets())))
        if not tf.SetPreset(str(preset), volume.Statistics()):
            raise ValueError(tf.GetErrorMessage())
    else:
        for s, r, g, b in _points("color", color, 4):
            tf.AddColorPoint(float(s), float(r), float(g), float(b))
        for s, a in _points("opacity", opacity, 2):
            tf.AddOpacityPoint(float(s), float(a))
        if color is None and opacity is None:
            raise ValueError("give color points, opacity points or a preset")
    if interpolation is not None:
        if interpolation not in ("linear", "nearest"):
            raise ValueError("interpolation must be 'linear' or 'nearest', got %r" % (interpolation,))
        tf.SetInterpolation(1 if interpolation == "linear" else 0)
    if not tf.Check():
        raise ValueError(tf.GetErrorMessage())
    return tf


def _default_property(volume):
    """The scene file's default: a gray ramp and an opacity ramp over the data range."""
    lo, hi = volume.Range
    hi = hi if hi > lo else lo + 1.0
    prop = vtkVolumeProperty()
    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.0, 0.0, 0.0)
    color.AddRGBPoint(hi, 1.0, 1.0, 1.0)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 1.0)
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(1.0)
    return prop


# ----------------------------------------------------------------------------- views and displays
class Display:
    """A volume shown in a view: its mapper (by name), vtkVolume and vtkVolumeProperty."""

    def __init__(self, view, volume, mapper, sample_distance, slab_steps):
        self.View = view
        self.Volume = volume
        self.MapperName = mapper
        self.Mapper = _scene.vtkHybridRenderSetup.NewMapper(mapper, sample_distance, slab_steps, False)
        if self.Mapper is None:
            raise HybridVRError("mapper %r is not available in this build" % mapper)
        self._image_sample_distance = 1.0
        self.Mapper.SetInputData(volume.Image)
        self.Property = _default_property(volume)
        self.Actor = vtkVolume()
        self.Actor.SetMapper(self.Mapper)
        self.Actor.SetProperty(self.Property)
        if volume.Matrix is not None:
            self.Actor.SetUserMatrix(volume.Matrix)

    def SetTransferFunction(self, color=None, opacity=None, preset=None, interpolation=None):
        tf = _transfer_function(color, opacity, preset, self.Volume, interpolation)
        if not tf.Apply(self.Property):
            raise ValueError(tf.GetErrorMessage())
        return tf

    def SetBlendMode(self, name):
        if name not in BLEND_MODES:
            raise ValueError("unknown blend mode %r; choose one of %s" % (name, ", ".join(BLEND_MODES)))
        if name == "average" and self.MapperName == "vtk-cpu":
            raise ValueError("the vtk-cpu mapper cannot render blend mode 'average'")
        self.Mapper.SetBlendMode(BLEND_MODES[name])

    def SetShading(self, enabled=True, ambient=None, diffuse=None, specular=None, specular_power=None):
        for name, value in (("ambient", ambient), ("diffuse", diffuse), ("specular", specular)):
            if value is not None and not 0.0 <= _finite(name, value) <= 1.0:
                raise ValueError("%s must be in [0, 1], got %r" % (name, value))
        if specular_power is not None and not 0.0 <= _finite("specular_power", specular_power) <= 128.0:
            raise ValueError("specular_power must be in [0, 128], got %r" % (specular_power,))
        self.Property.SetShade(1 if enabled else 0)
        for setter, value in ((self.Property.SetAmbient, ambient), (self.Property.SetDiffuse, diffuse),
                              (self.Property.SetSpecular, specular),
                              (self.Property.SetSpecularPower, specular_power)):
            if value is not None:
                setter(float(value))

    def SetSampleDistance(self, distance):
        _scene.vtkHybridRenderSetup.ConfigureSampling(
            self.Mapper, _positive("sample_distance", distance), self._slab_steps(), False)
        _scene.vtkHybridRenderSetup.ConfigureImageSampling(self.Mapper, self._image_sample_distance)

    def SetImageSampleDistance(self, pixels):
        """A ray every `pixels` pixels (1 to 32; 1: a ray per pixel), the image interpolated
        between them: every mapper's ImageSampleDistance, fixed (VTK's fixed-point mapper does not
        adapt it). Fewer rays make a faster, blurrier frame."""
        value = _finite("image_sample_distance", pixels)
        if not 1.0 <= value <= 32.0:
            raise ValueError("image_sample_distance must be in [1, 32], got %r" % (pixels,))
        self._image_sample_distance = value
        _scene.vtkHybridRenderSetup.ConfigureImageSampling(self.Mapper, value)

    def _slab_steps(self):
        return self.Mapper.GetSlabSteps() if hasattr(self.Mapper, "GetSlabSteps") else 32

    def Statistics(self):
        """The hybrid mapper's statistics of the last frame (GetFrameStatisticsJSON()), {} for
        VTK's mappers."""
        if hasattr(self.Mapper, "GetFrameStatisticsJSON"):
            return json.loads(self.Mapper.GetFrameStatisticsJSON())
        return {}


class View:
    """A headless render window with one renderer, its camera and the volumes shown in it."""

    def __init__(self, size=(512, 512), background=(0.0, 0.0, 0.0), window=None):
        self._size = _size(size)
        background = _vector("background", background)
        if window is not None and not _headless.vtkHybridRenderWindowFactory.IsBackendName(str(window)):
            raise ValueError("unknown window backend %r; choose one of %s"
                             % (window, _headless.vtkHybridRenderWindowFactory.GetBackendNames()))
        with _Messages():
            self.Window = _scene.vtkHybridRenderSetup.NewRenderWindow(
                None if window is None else str(window), self._size[0], self._size[1])
        if self.Window is None:
            raise HybridVRError(_headless.vtkHybridRenderWindowFactory.GetLastError())
        self.Backend = _headless.vtkHybridRenderWindowFactory.GetLastBackend()
        self.GLRenderer = _headless.vtkHybridRenderWindowFactory.GetLastRenderer()
        self.Renderer = vtkRenderer()
        self.Renderer.SetBackgroundAlpha(0.0)
        self.Renderer.SetNearClippingPlaneTolerance(0.001)
        self.Window.AddRenderer(self.Renderer)
        self.SetBackground(*background)
        self._displays = {}
        self._camera_set = False

    @property
    def Size(self):
        return list(self._size)

    @Size.setter
    def Size(self, size):
        self._size = _size(size)
        self.Window.SetSize(self._size[0], self._size[1])

    @property
    def Camera(self):
        return self.Renderer.GetActiveCamera()

    @property
    def Displays(self):
        return list(self._displays.values())

    def SetBackground(self, r, g, b):
        rgb = _vector("background", (r, g, b))
        if not all(0.0 <= v <= 1.0 for v in rgb):
            raise ValueError("background must be 3 numbers in [0, 1], got %r" % (rgb,))
        self.Renderer.SetBackground(*rgb)

    def Close(self):
        """Release the window (a view cannot render afterwards)."""
        for display in self.Displays:
            display.Mapper.ReleaseGraphicsResources(self.Window)
        self.Window.Finalize()
        self._displays.clear()
        if _state["view"] is self:
            _state["view"] = None


def CreateView(size=(512, 512), background=(0.0, 0.0, 0.0), window=None):
    """A new headless view (it becomes the active one). window: a backend name of
    vtkHybridRenderWindowFactory (auto, egl, glx, ...); default $HYBRIDVR_WINDOW, else auto."""
    view = View(size, background, window)
    _state["view"] = view
    return view


def GetActiveView():
    """The active view (one is created, 512 x 512, when there is none)."""
    if _state["view"] is None:
        CreateView()
    return _state["view"]


def SetActiveView(view):
    if not isinstance(view, View):
        raise ValueError("expected a View (from CreateView), got %r" % (view,))
    _state["view"] = view


def _view(view):
    if view is None:
        return GetActiveView()
    if not isinstance(view, View):
        raise ValueError("expected a View (from CreateView), got %r" % (view,))
    return view


def SetViewSize(width, height, view=None):
    """Image size in pixels (integers in [1, 16384])."""
    _view(view).Size = (width, height)


def SetBackground(r, g, b, view=None):
    """Background color, each in [0, 1]; the saved alpha stays the volume's opacity."""
    _view(view).SetBackground(r, g, b)


def Show(volume=None, view=None, mapper="hybrid", preset=None, color=None, opacity=None,
         shade=None, blend_mode=None, sample_distance=None, slab_steps=32):
    """Show a volume in a view (default: the active ones) and return its Display.

    mapper: hybrid, vtk-gpu or vtk-cpu. preset (Presets()) or color/opacity points:
    color [[scalar, r, g, b], ...], opacity [[scalar, a], ...], scalars increasing, values in
    [0, 1]. sample_distance in world units (default: half the smallest voxel spacing);
    slab_steps: the hybrid mapper's N. The first volume shown resets the camera."""
    volume = _volume(volume)
    view = _view(view)
    _mapper_name(mapper)
    if sample_distance is None:
        sample_distance = 0.5 * min(volume.Spacing)
    sample_distance = _positive("sample_distance", sample_distance)
    if not isinstance(slab_steps, int) or slab_steps < 1:
        raise ValueError("slab_steps must be an integer >= 1, got %r" % (slab_steps,))
    tf = None
    if preset is not None or color is not None or opacity is not None:
        tf = _transfer_function(color, opacity, preset, volume)
    if blend_mode is not None and blend_mode not in BLEND_MODES:
        raise ValueError("unknown blend mode %r; choose one of %s" % (blend_mode, ", ".join(BLEND_MODES)))
    old = view._displays.get(id(volume))
    display = Display(view, volume, mapper, sample_distance, slab_steps)
    if tf is not None:
        tf.Apply(display.Property)
    if shade is not None:
        display.SetShading(bool(shade))
    if blend_mode is not None:
        display.SetBlendMode(blend_mode)
    if old is not None:
        Hide(volume, view)
    view._displays[id(volume)] = display
    view.Renderer.AddVolume(display.Actor)
    _state["volume"] = volume
    if not view._camera_set:
        ResetCamera(view)
    return display


def Hide(volume=None, view=None):
    """Take a volume out of a view."""
    volume = _volume(volume)
    view = _view(view)
    display = view._displays.pop(id(volume), None)
    if display is not None:
        view.Renderer.RemoveVolume(display.Actor)
        display.Mapper.ReleaseGraphicsResources(view.Window)


def GetDisplay(volume=None, view=None):
    """The Display of a volume in a view (ValueError when it is not shown there)."""
    volume = _volume(volume)
    display = _view(view)._displays.get(id(volume))
    if display is None:
        raise ValueError("%r is not shown in this view: call Show() first" % (volume,))
    return display


def ApplyPreset(name, volume=None, view=None):
    """Use a transfer-function preset (Presets()) for a shown volume. CT presets are in
    Hounsfield units; mri spans the volume's 1st to 99.5th percentile; label-map gives each
    integer label a color (label 0 transparent)."""
    return GetDisplay(volume, view).SetTransferFunction(preset=name)


def SetTransferFunction(color=None, opacity=None, volume=None, view=None, interpolation=None):
    """Transfer-function points for a shown volume: color [[scalar, r, g, b], ...] and/or
    opacity [[scalar, a], ...], scalars strictly increasing, r, g, b, a in [0, 1]."""
    return GetDisplay(volume, view).SetTransferFunction(color, opacity, None, interpolation)


# ----------------------------------------------------------------------------- camera
def _camera_changed(view):
    view._camera_set = True
    view.Renderer.ResetCameraClippingRange()


def ResetCamera(view=None):
    """The scene file's default camera: looking at the center of what is shown from -y, z up,
    at the distance that fits it in the view angle."""
    view = _view(view)
    if not view._displays:
        raise ValueError("nothing is shown in the view: call Show() first")
    camera = view.Camera
    bounds = view.Renderer.ComputeVisiblePropBounds()
    center = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
    camera.SetFocalPoint(center)
    camera.SetPosition(center[0], center[1] - 1.0, center[2])
    camera.SetViewUp(0.0, 0.0, 1.0)
    view.Renderer.ResetCamera()
    view._camera_set = False
    view.Renderer.ResetCameraClippingRange()


def _move_camera(view, move):
    view = _view(view)
    move(view.Camera)
    _camera_changed(view)


def Azimuth(degrees, view=None):
    """Turn the camera about the view-up axis through the focal point."""
    degrees = _finite("azimuth degrees", degrees)
    _move_camera(view, lambda camera: camera.Azimuth(degrees))


def Elevation(degrees, view=None):
    """Turn the camera up or down about the focal point (the view up follows)."""
    degrees = _finite("elevation degrees", degrees)
    _move_camera(view, lambda camera: (camera.Elevation(degrees), camera.OrthogonalizeViewUp()))


def Roll(degrees, view=None):
    """Turn the camera about its view direction."""
    degrees = _finite("roll degrees", degrees)
    _move_camera(view, lambda camera: camera.Roll(degrees))


def Zoom(factor, view=None):
    """Narrow the view angle by factor (> 1 magnifies); the camera does not move."""
    factor = _positive("zoom factor", factor)
    _move_camera(view, lambda camera: camera.Zoom(factor))


def Dolly(factor, view=None):
    """Move the camera toward the focal point (factor > 1) or away (< 1)."""
    factor = _positive("dolly factor", factor)
    _move_camera(view, lambda camera: camera.Dolly(factor))


def SetCamera(position=None, focal_point=None, view_up=None, view_angle=None, parallel=None,
              parallel_scale=None, view=None):
    """Set any of the camera's position, focal point, view up, view angle (degrees, in
    (0, 180)), parallel projection and its scale (> 0). Nothing changes when a value is bad."""
    view = _view(view)
    camera = view.Camera
    p = _vector("position", position) if position is not None else list(camera.GetPosition())
    f = _vector("focal_point", focal_point) if focal_point is not None else list(camera.GetFocalPoint())
    u = _vector("view_up", view_up) if view_up is not None else list(camera.GetViewUp())
    d = [f[i] - p[i] for i in range(3)]
    if math.sqrt(sum(x * x for x in d)) == 0.0:
        raise ValueError("the camera position must differ from the focal point, both are %r" % (p,))
    cross = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]]
    if math.sqrt(sum(x * x for x in cross)) <= 1e-12 * math.sqrt(sum(x * x for x in d)) * \
            math.sqrt(sum(x * x for x in u)):
        raise ValueError("view_up %r must not be zero or parallel to the view direction %r" % (u, d))
    if view_angle is not None:
        view_angle = _finite("view_angle", view_angle)
        if not 0.0 < view_angle < 180.0:
            raise ValueError("view_angle must be in (0, 180) degrees, got %r" % (view_angle,))
    if parallel_scale is not None:
        parallel_scale = _positive("parallel_scale", parallel_scale)
    camera.SetPosition(p)
    camera.SetFocalPoint(f)
    camera.SetViewUp(u)
    if view_angle is not None:
        camera.SetViewAngle(view_angle)
    if parallel is not None:
        camera.SetParallelProjection(bool(parallel))
    if parallel_scale is not None:
        camera.SetParallelScale(parallel_scale)
    _camera_changed(view)


def GetCamera(view=None):
    """The camera as a dict (the keys of SetCamera and of a scene file's "camera")."""
    camera = _view(view).Camera
    return {"position": list(camera.GetPosition()), "focal_point": list(camera.GetFocalPoint()),
            "view_up": list(camera.GetViewUp()), "view_angle": camera.GetViewAngle(),
            "parallel": bool(camera.GetParallelProjection()),
            "parallel_scale": camera.GetParallelScale()}


def _keep_camera(view):
    saved = GetCamera(view)
    set_before = view._camera_set

    def restore():
        SetCamera(saved["position"], saved["focal_point"], saved["view_up"], saved["view_angle"],
                  saved["parallel"], saved["parallel_scale"], view=view)
        view._camera_set = set_before
    return restore


class CameraPath:
    """Camera positions of Orbit() or FlyThrough(): iterating moves the view's camera before
    each frame index is yielded and puts it back at the end; len() is the frame count."""

    def __init__(self, make, frames):
        self._make = make
        self._frames = frames

    def __len__(self):
        return self._frames

    def __iter__(self):
        return self._make()


def Orbit(frames=36, degrees=360.0, elevation=0.0, view=None):
    """Camera positions on a circle about the view-up axis through the focal point, as a
    generator: the camera is moved before each frame index is yielded, and put back at the end.

        for i in Orbit(36): SaveScreenshot("orbit_%02d.png" % i)"""
    if not isinstance(frames, int) or not 1 <= frames <= 100000:
        raise ValueError("frames must be an integer in [1, 100000], got %r" % (frames,))
    degrees = _finite("degrees", degrees)
    elevation = _finite("elevation", elevation)
    if not -89.0 <= elevation <= 89.0:
        raise ValueError("elevation must be in [-89, 89] degrees, got %r" % (elevation,))
    view = _view(view)
    return CameraPath(lambda: _orbit(view, frames, degrees, elevation), frames)


def _orbit(view, frames, degrees, elevation):
    restore = _keep_camera(view)
    start = GetCamera(view)
    try:
        for i in range(frames):
            SetCamera(start["position"], start["focal_point"], start["view_up"], view=view)
            view.Camera.Elevation(elevation)
            view.Camera.Azimuth(degrees * i / frames)
            _camera_changed(view)
            yield i
    finally:
        restore()


def FlyThrough(path, frames=100, look_ahead=None, view_angle=60.0, view_up=None, view=None):
    """A camera flying along a path of world points (e.g. the centerline of a colon in a CT),
    as a generator: before frame i is yielded the camera is at arc length i / (frames - 1) of
    the path, looking at the point `look_ahead` further on (default: 1/20 of the path), with a
    view up carried along the path from `view_up` (default z, or y when the path starts along z).
    The camera is put back at the end."""
    points = [_vector("path point %d" % (i + 1), p) for i, p in enumerate(_as_list("path", path))]
    if len(points) < 2:
        raise ValueError("a fly-through path needs at least 2 points, got %d" % len(points))
    if not isinstance(frames, int) or not 1 <= frames <= 100000:
        raise ValueError("frames must be an integer in [1, 100000], got %r" % (frames,))
    lengths = [0.0]
    for a, b in zip(points, points[1:]):
        lengths.append(lengths[-1] + math.dist(a, b))
    if lengths[-1] <= 0.0:
        raise ValueError("the fly-through path has length 0 (all its points are the same)")
    look_ahead = lengths[-1] / 20.0 if look_ahead is None else _positive("look_ahead", look_ahead)
    view_angle = _finite("view_angle", view_angle)
    if not 0.0 < view_angle < 180.0:
        raise ValueError("view_angle must be in (0, 180) degrees, got %r" % (view_angle,))
    up = _vector("view_up", view_up) if view_up is not None else None
    view = _view(view)
    return CameraPath(lambda: _fly(view, points, lengths, frames, look_ahead, view_angle, up), frames)


def _as_list(name, value):
    try:
        return list(value)
    except TypeError:
        raise ValueError("%s must be a list of points, got %r" % (name, value)) from None


def _along(points, lengths, s):
    s = min(max(s, 0.0), lengths[-1])
    for i in range(1, len(lengths)):
        if s <= lengths[i] or i == len(lengths) - 1:
            seg = lengths[i] - lengths[i - 1]
            t = (s - lengths[i - 1]) / seg if seg > 0 else 0.0
            return [points[i - 1][k] + t * (points[i][k] - points[i - 1][k]) for k in range(3)]
    return list(points[-1])


def _normalized(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v] if n > 0 else None


def _fly(view, points, lengths, frames, look_ahead, view_angle, up):
    restore = _keep_camera(view)
    total = lengths[-1]
    try:
        for i in range(frames):
            s = total * i / (frames - 1) if frames > 1 else 0.0
            position = _along(points, lengths, s)
            ahead = _along(points, lengths, s + look_ahead)
            if s + look_ahead > total:  # near the end: keep the last direction
                back = _along(points, lengths, total - look_ahead)
                ahead = [position[k] + (points[-1][k] - back[k]) for k in range(3)]
            direction = _normalized([ahead[k] - position[k] for k in range(3)])
            if direction is None:
                direction = _normalized([points[-1][k] - points[-2][k] for k in range(3)])
            if up is None:
                up = [0.0, 1.0, 0.0] if abs(direction[2]) > 0.9 else [0.0, 0.0, 1.0]
            # Carry the view up along: its part orthogonal to the new direction.
            dot = sum(up[k] * direction[k] for k in range(3))
            carried = _normalized([up[k] - dot * direction[k] for k in range(3)])
            up = carried if carried is not None else _normalized(
                [direction[1], -direction[0], 0.0]) or [1.0, 0.0, 0.0]
            SetCamera(position, [position[k] + direction[k] for k in range(3)], up,
                      view_angle=view_angle, view=view)
            yield i
    finally:
        restore()


# ----------------------------------------------------------------------------- rendering
_STAGES = ("ray_determination", "upload", "slab", "hole_prediction", "hole_filling", "composite")


def _render(view):
    if not view._displays:
        raise ValueError("nothing is shown in the view: call Show() first")
    with _Messages() as messages:
        start = time.perf_counter()
        view.Window.Render()
        view.Window.WaitForCompletion()
        frame_ms = 1000.0 * (time.perf_counter() - start)
        if messages.GetNumberOfErrors() > 0:
            raise HybridVRError("rendering failed: " + messages.GetFirstError())
    for display in view.Displays:
        error = display.Mapper.GetLastError() if hasattr(display.Mapper, "GetLastError") else ""
        if error:
            raise HybridVRError("rendering failed (hybrid): " + error)
    return _statistics(view, frame_ms)


def _statistics(view, frame_ms):
    """The statistics of the frame: the keys of `hybridvr render --stats` (zeros for VTK's
    mappers), the hybrid mapper's own merged in."""
    displays = view.Displays
    stats = {"mapper": displays[0].MapperName, "window": view.Backend,
             "gl_renderer": view.GLRenderer, "width": view.Size[0], "height": view.Size[1],
             "frame_ms": frame_ms, "stages_ms": {s: 0.0 for s in _STAGES}, "rays": 0,
             "hole_rays": 0, "gpu_samples": 0, "skipped_samples": 0, "shader_features": [],
             "passes": []}
    own = displays[0].Statistics()
    for key, value in own.items():
        if key == "stages_ms" and isinstance(value, dict):
            stats["stages_ms"].update(value)
        elif key == "frame_ms":
            stats["mapper_frame_ms"] = value
        elif key not in ("mapper", "window", "gl_renderer", "width", "height"):
            stats[key] = value
    stats["volumes"] = [d.Volume.FileName for d in displays]
    stats["camera"] = GetCamera(view)
    return stats


def Render(view=None):
    """Render a frame; return its statistics (a dict: frame_ms, stages_ms, rays, passes, ...)."""
    return _render(_view(view))


def _check_output(filename, check):
    if not isinstance(filename, (str, os.PathLike)) or not str(filename):
        raise ValueError("a file name is needed, got %r" % (filename,))
    path = os.path.abspath(os.fspath(filename))
    problem = check(path)
    if problem:
        raise ValueError(problem)
    folder = os.path.dirname(path)
    if not os.path.isdir(folder):
        raise FileNotFoundError("the folder %s does not exist (create it first)" % folder)
    if not os.access(folder, os.W_OK):
        raise PermissionError("the folder %s is not writable" % folder)
    if os.path.isdir(path):
        raise IsADirectoryError("%s is a folder" % path)
    return path


def _temporary(path):
    folder, name = os.path.split(path)
    return os.path.join(folder, ".hybridvr-%d-%s" % (os.getpid(), name))


def _write_json(path, data):
    temporary = _temporary(path)
    with open(temporary, "w") as out:
        json.dump(data, out, indent=2)
        out.write("\n")
    return temporary


def _capture(view, keeps_float):
    """Render a frame and read it back: float32 RGBA for formats that keep float."""
    if keeps_float:
        capture = _tools.vtkHybridFloatCapture()
        if not capture.SetRenderer(view.Renderer):
            raise HybridVRError(capture.GetErrorMessage())
        try:
            stats = _render(view)
            ok = capture.Capture()
            image = vtkImageData()
            image.DeepCopy(capture.GetOutput())
        finally:
            capture.SetRenderer(None)
        if not ok:
            raise HybridVRError("cannot read the image back: " + capture.GetErrorMessage())
        return image, stats
    stats = _render(view)
    capture = _io.vtkHybridWindowCapture()
    capture.SetRenderWindow(view.Window)
    capture.SetShouldRender(False)
    with _Messages():
        ok = capture.Capture()
    if not ok:
        raise HybridVRError("cannot read the image back: " + capture.GetErrorMessage())
    image = vtkImageData()
    image.DeepCopy(capture.GetOutput())
    return image, stats


def _write_image(image, path, stats):
    writer = _io.vtkOIIOImageWriter()
    writer.SetInputData(_tools.vtkHybridImageFormats.NewImageForFile(image, path))
    writer.SetFileName(path)
    writer.SetAttribute("hybridvr:mapper", stats["mapper"])
    writer.SetAttribute("hybridvr:window", stats["window"])
    writer.SetAttribute("hybridvr:frame_ms", float(stats["frame_ms"]))
    writer.SetAttribute("hybridvr:camera", json.dumps(stats["camera"]))
    writer.SetAttribute("hybridvr:statistics", json.dumps(stats))
    with _Messages():
        ok = writer.Write()
    if not ok:
        raise HybridVRError(writer.GetErrorMessage())


def SaveScreenshot(filename, view=None, statistics=None, image_resolution=None):
    """Render the view and write it to filename, in any format OpenImageIO writes (chosen by
    extension): .exr, .tif, .hdr and .fits keep the renderer's float32 values (it draws into a
    float target), the others are 8-bit; formats without alpha get RGB (the volume over the
    background), the others RGBA (A = accumulated opacity). image_resolution: [w, h] for this
    view from now on. statistics: also write the frame's statistics there as JSON. Returns
    the statistics (a dict). On failure no file is written."""
    view = _view(view)
    path = _check_output(filename, _tools.vtkHybridImageFormats.CheckImageFileName)
    stats_path = None
    if statistics is not None:
        stats_path = _check_output(statistics, lambda p: "")
        if stats_path == path:
            raise ValueError("the image and its statistics must be two files, both are %s" % path)
    if image_resolution is not None:
        view.Size = image_resolution
    image, stats = _capture(view, _tools.vtkHybridImageFormats.KeepsFloat(path))
    stats["file"] = path
    temporary = _write_json(stats_path, stats) if stats_path else None
    try:
        _write_image(image, path, stats)
    except BaseException:
        if temporary:
            os.unlink(temporary)
        raise
    if temporary:
        os.replace(temporary, stats_path)
    return stats


def SaveScreenshots(pattern, cameras, view=None, progress=True, statistics=None):
    """A batch over camera positions: for each index i that `cameras` yields (Orbit(),
    FlyThrough(), or any iterable), SaveScreenshot(pattern % i). The images go to hidden names
    first and are renamed when all are done (nothing is left on failure). statistics: a JSON
    file of every frame's statistics. Returns the list of statistics."""
    view = _view(view)
    if not isinstance(pattern, str) or "%" not in pattern:
        raise ValueError("the pattern must hold a frame number format such as %%04d, got %r" % (pattern,))
    try:
        first, second = pattern % 0, pattern % 1
    except (TypeError, ValueError):
        raise ValueError("the pattern must hold one integer format such as %%04d, got %r" % (pattern,)) from None
    if first == second:
        raise ValueError("the pattern %r gives the same name to every frame" % pattern)
    _check_output(first, _tools.vtkHybridImageFormats.CheckImageFileName)
    stats_path = _check_output(statistics, lambda p: "") if statistics is not None else None
    done, results = [], []
    try:
        for i in (Progress(cameras, label="screenshots") if progress else cameras):
            path = _check_output(pattern % i, _tools.vtkHybridImageFormats.CheckImageFileName)
            image, stats = _capture(view, _tools.vtkHybridImageFormats.KeepsFloat(path))
            stats["file"] = path
            temporary = _temporary(path)
            _write_image(image, temporary, stats)
            done.append((temporary, path))
            results.append(stats)
        temporary_stats = _write_json(stats_path, {"frames": results}) if stats_path else None
    except BaseException:
        for temporary, _ in done:
            if os.path.exists(temporary):
                os.unlink(temporary)
        raise
    for temporary, path in done:
        os.replace(temporary, path)
    if stats_path:
        os.replace(temporary_stats, stats_path)
    return results


def SaveAnimation(filename, cameras, fps=12.0, view=None, progress=True):
    """Render a frame for each index `cameras` yields (Orbit(), FlyThrough(), ...) and write them
    as one animation: .gif (OpenImageIO) or .mp4 (needs the ffmpeg program). Returns the list
    of statistics. On failure no file is written."""
    view = _view(view)
    path = _check_output(filename, _tools.vtkHybridImageFormats.CheckAnimationFileName)
    fps = _finite("fps", fps)
    if not 0.0 < fps <= 100.0:
        raise ValueError("fps must be in (0, 100], got %r" % (fps,))
    writer = _tools.vtkHybridAnimationWriter()
    writer.SetFileName(path)
    writer.SetFramesPerSecond(fps)
    results = []
    for _ in (Progress(cameras, label="animation") if progress else cameras):
        image, stats = _capture(view, False)
        if not writer.AddFrame(image):
            raise HybridVRError(writer.GetErrorMessage())
        results.append(stats)
    if not writer.Write():
        raise HybridVRError(writer.GetErrorMessage())
    return results


def RenderFiles(files, output="{stem}.png", preset=None, view=None, progress=True,
                stop_on_error=False, **show_options):
    """A batch over volume files: open each, show it (preset, color, opacity, mapper, ... as
    Show() takes them), reset the camera, SaveScreenshot(output.format(stem=, name=, index=)).
    A file that fails is reported on stderr and the batch goes on (unless stop_on_error);
    at the end BatchError lists the failures. Returns one dict per file: input, output, error,
    statistics."""
    files = [os.fspath(f) for f in _as_list("files", files)]
    if not isinstance(output, str):
        raise ValueError("output must be a file name pattern such as '{stem}.png', got %r" % (output,))
    try:
        names = [output.format(stem=_stem(f), name=os.path.basename(f), index=i)
                 for i, f in enumerate(files)]
        same = output.format(stem="a", name="a", index=0) == output.format(stem="b", name="b", index=1)
    except (KeyError, IndexError, ValueError) as error:
        raise ValueError("output %r: use the fields {stem}, {name} and {index} (%s)" % (output, error)) from None
    if len(files) > 1 and same:
        raise ValueError("the output %r gives every file the same name: use {stem}, {name} or "
                         "{index}" % output)
    for name in names:
        _check_output(name, _tools.vtkHybridImageFormats.CheckImageFileName)
    if preset is not None and not _tools.vtkHybridTransferFunction.IsPresetName(str(preset)):
        raise ValueError("unknown preset %r; choose one of %s" % (preset, ", ".join(Presets())))
    view = _view(view)
    results = []
    for path, name in (Progress(list(zip(files, names)), label="files") if progress
                       else zip(files, names)):
        result = {"input": path, "output": None, "error": None, "statistics": None}
        volume = None
        try:
            volume = OpenVolume(path)
            Show(volume, view, preset=preset, **show_options)
            ResetCamera(view)
            result["statistics"] = SaveScreenshot(name, view)
            result["output"] = os.path.abspath(name)
        except (HybridVRError, ValueError, OSError) as error:
            result["error"] = str(error)
            print("hybridvr: %s: %s" % (path, error), file=sys.stderr)
            if stop_on_error:
                raise
        finally:
            if volume is not None and id(volume) in view._displays:
                Hide(volume, view)
        results.append(result)
    if any(r["error"] for r in results):
        raise BatchError(results)
    return results


def _stem(path):
    name = os.path.basename(os.path.normpath(path))
    for ext in (".nii.gz", ".vti", ".mhd", ".mha", ".nii", ".nrrd", ".nhdr", ".vtk"):
        if name.lower().endswith(ext):
            return name[: -len(ext)]
    return name


# ----------------------------------------------------------------------------- progress
class Progress:
    """Wrap an iterable and draw a progress bar on stderr while it is consumed:
    `label [##########..........] 12/36 33% 0.4 s/item, 10 s left` (rewritten in place on a
    terminal; elsewhere one line per tenth of the way).

        for path in Progress(files, label="render"): ..."""

    def __init__(self, iterable, total=None, label="hybridvr", stream=None, width=30):
        self.iterable = iterable
        if total is None:
            try:
                total = len(iterable)
            except TypeError:
                total = None
        self.total = total
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.width = width

    def __iter__(self):
        start = time.perf_counter()
        terminal = hasattr(self.stream, "isatty") and self.stream.isatty()
        last_tenth = -1
        count = 0
        for item in self.iterable:
            yield item
            count += 1
            elapsed = time.perf_counter() - start
            if self.total:
                tenth = int(10 * count / self.total)
                if terminal or tenth != last_tenth or count == self.total:
                    last_tenth = tenth
                    self._draw(count, elapsed, terminal)
            elif terminal:
                self._draw(count, elapsed, terminal)
        if count and terminal:
            self.stream.write("\n")
            self.stream.flush()

    def _draw(self, count, elapsed, terminal):
        per = elapsed / count
        if self.total:
            filled = int(self.width * count / self.total)
            bar = "#" * filled + "." * (self.width - filled)
            left = per * (self.total - count)
            text = "%s [%s] %d/%d %d%% %.2f s/item, %.0f s left" % (
                self.label, bar, count, self.total, 100 * count // self.total, per, left)
        else:
            text = "%s %d items, %.2f s/item" % (self.label, count, per)
        self.stream.write(("\r" + text) if terminal else (text + "\n"))
        self.stream.flush()


# ----------------------------------------------------------------------------- on screen
def Interact(view=None, frames=None):
    """Show the view in a window on the screen, with VTK's trackball camera (left drag turns,
    right drag zooms, middle drag pans, q closes). It needs an X display (run under
    `xvfb-run -a` for a virtual one); headless work needs none (SaveScreenshot).
    frames: render that many frames turning the camera a full circle, then return (no
    interaction: for tests and demos). The view renders headless again afterwards."""
    import vtkmodules.vtkRenderingUI  # noqa: F401  (the X interactor)
    from vtkmodules.vtkInteractionStyle import vtkInteractorStyleTrackballCamera
    from vtkmodules.vtkRenderingCore import vtkRenderWindow, vtkRenderWindowInteractor

    view = _view(view)
    if frames is not None and (not isinstance(frames, int) or frames < 1):
        raise ValueError("frames must be an integer >= 1, got %r" % (frames,))
    if not view._displays:
        raise ValueError("nothing is shown in the view: call Show() first")
    with _Messages():
        probe = _headless.vtkHybridRenderWindowFactory.CreateRenderWindow("glx")
    if probe is None:
        raise HybridVRError("an interactive window needs an X display (%s); run under xvfb-run -a "
                            "for a virtual one, or save images headless with SaveScreenshot()"
                            % _headless.vtkHybridRenderWindowFactory.GetLastError())
    probe.Finalize()
    del probe
    screen = vtkRenderWindow()
    screen.SetSize(*view.Size)
    screen.SetWindowName("hybridvr")
    screen.SetMultiSamples(0)
    for display in view.Displays:
        display.Mapper.ReleaseGraphicsResources(view.Window)
    view.Window.RemoveRenderer(view.Renderer)
    screen.AddRenderer(view.Renderer)
    interactor = vtkRenderWindowInteractor()
    interactor.SetRenderWindow(screen)
    interactor.SetInteractorStyle(vtkInteractorStyleTrackballCamera())
    # While the trackball turns the view (the interactor asks for 15 frames a second) the hybrid
    # mappers thin their rays out to what that allows; still frames cast a ray per pixel.
    adjusted = [d.Mapper for d in view.Displays
                if hasattr(d.Mapper, "SetAutoAdjustImageSampleDistances")
                and not d.Mapper.GetAutoAdjustImageSampleDistances()]
    for mapper in adjusted:
        mapper.SetAutoAdjustImageSampleDistances(True)
    try:
        interactor.Initialize()
        if frames is None:
            screen.Render()
            interactor.Start()
        else:
            for _ in range(frames):
                view.Camera.Azimuth(360.0 / frames)
                view.Renderer.ResetCameraClippingRange()
                screen.Render()
    finally:
        for mapper in adjusted:
            mapper.SetAutoAdjustImageSampleDistances(False)
        for display in view.Displays:
            display.Mapper.ReleaseGraphicsResources(screen)
        screen.RemoveRenderer(view.Renderer)
        screen.Finalize()
        interactor.SetRenderWindow(None)
        view.Window.AddRenderer(view.Renderer)
