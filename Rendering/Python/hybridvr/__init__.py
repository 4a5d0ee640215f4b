"""hybridvr: hybrid CPU/GPU volumetric ray casting for VTK.

Importing the package imports VTK's rendering back ends (so that the object factories are
registered) and every wrapped hybridvr module that the build produced.
"""
import importlib as _importlib

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL factories)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

_MODULES = (
    "hybridvrRenderingHeadless",
    "hybridvrIOOIIO",
    "hybridvrRenderingHybridVolume",
    "hybridvrRenderingReference",
    "hybridvrRenderingScene",
    "hybridvrPluginVTK",
)

for _name in _MODULES:
    try:
        _mod = _importlib.import_module("." + _name, __name__)
    except ImportError as _err:  # a module that the build left out
        if "No module named" not in str(_err):
            raise
        continue
    for _key in dir(_mod):
        if _key.startswith("vtk"):
            globals()[_key] = getattr(_mod, _key)
del _importlib, _name


def frame_statistics(mapper):
    """The last frame's statistics of a vtkHybridVolumeRayCastMapper as a dict (the keys of
    DESIGN.md section 4: frame_ms, stages_ms, rays, hole_rays, gpu_samples, skipped_samples,
    shader_features, passes, and the mapper's own)."""
    import json

    return json.loads(mapper.GetFrameStatisticsJSON())
