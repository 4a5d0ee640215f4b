"""pvbatch script: a real volume shown with the "Hybrid Ray Cast" representation.

Loads the HybridRayCast plugin, opens the volume with ParaView's own reader, shows it with the
plugin's representation and a transfer function, saves a screenshot, then switches the same
display on the same view to ParaView's own "Volume" representation and saves another. Writes

    <out>/hybrid.png   the plugin's image         <out>/volume.png   ParaView's Volume image
    <out>/hybrid_settings.png  the plugin's image with SlabSteps 7, TileSize 32, no prediction
    <out>/hybrid_shaded.png, volume_shaded.png  both again with shading on
    <out>/run.json     ranks, the data's extent and cell arrays, the hybrid frame statistics
                       of both settings (read from Python through the representation)

Run by test_paraview_plugin.py, serially and under mpiexec:

    pvbatch hybrid_ray_cast.py --plugin HybridRayCast.so --data brainsmall.vti --out DIR
    mpiexec -n 2 pvbatch hybrid_ray_cast.py ... [--ghost-cells]

--ghost-cells puts a GhostCellsGenerator between the reader and the display, so that every
piece carries a layer of ghost cells (the representation must not render them twice).
"""
import argparse
import json
import os

from paraview import servermanager
from paraview.simple import (ColorBy, GetActiveCamera, GetColorTransferFunction,
                             GetOpacityTransferFunction, GhostCellsGenerator, LoadPlugin,
                             OpenDataFile, Render, SaveScreenshot, Show, UpdatePipeline,
                             CreateView, _DisableFirstRenderCameraReset)

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--data", required=True)
parser.add_argument("--array", default="density")
parser.add_argument("--out", required=True)
parser.add_argument("--size", type=int, nargs=2, default=[256, 256])
parser.add_argument("--ghost-cells", action="store_true")
parser.add_argument("--slab-steps", type=int, default=32)
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

LoadPlugin(args.plugin, remote=True, ns=globals())

source = OpenDataFile(args.data)
if args.ghost_cells:
    source = GhostCellsGenerator(Input=source)
    source.BuildIfRequired = 0  # ghost cells whatever the pipeline asks for
UpdatePipeline(proxy=source)

view = CreateView("RenderView")
view.ViewSize = list(args.size)
view.OrientationAxesVisibility = 0
view.Background = [0.1, 0.1, 0.15]
try:  # ParaView 5.10+: the palette background would override Background
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass

display = Show(source, view)
display.SetRepresentationType("Hybrid Ray Cast")
display.SlabSteps = args.slab_steps
ColorBy(display, ("POINTS", args.array))
lut = GetColorTransferFunction(args.array)
lut.RGBPoints = [0, 0.0, 0.0, 0.0, 60, 0.7, 0.35, 0.25, 120, 1.0, 0.85, 0.7, 255, 1.0, 1.0, 1.0]
lut.AutomaticRescaleRangeMode = "Never"
opacity = GetOpacityTransferFunction(args.array)
opacity.Points = [0, 0.0, 0.5, 0.0, 40, 0.0, 0.5, 0.0, 90, 0.15, 0.5, 0.0, 255, 0.8, 0.5, 0.0]
opacity.AllowDuplicateScalars = 1

info = source.GetDataInformation()
bounds = info.GetBounds()
center = [0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)]
# A three-quarter view of the face (brainsmall's head points to -y, its face to -x), kept:
# paraview.simple would otherwise reset the camera at the first render after Show().
_DisableFirstRenderCameraReset()
camera = GetActiveCamera()
direction = [-0.8, -0.25, 0.55]
norm = sum(d * d for d in direction) ** 0.5
camera.SetFocalPoint(*center)
camera.SetPosition(*[center[a] + 230.0 * direction[a] / norm for a in range(3)])
camera.SetViewUp(0, -1, 0)
camera.SetViewAngle(30)
view.CenterOfRotation = center

Render(view)
SaveScreenshot(os.path.join(args.out, "hybrid.png"), view, ImageResolution=list(args.size))


def frame_statistics():
    """The hybrid mapper's last frame, as the representation reports it to Python."""
    display.UpdatePropertyInformation()
    return json.loads(display.GetProperty("HybridFrameStatistics").GetElement(0) or "{}")


statistics = frame_statistics()

# The plugin's settings reach the mapper: other values, the same picture (hole prediction never
# changes it; SlabSteps and TileSize only split the same samples differently).
display.SlabSteps = 7
display.TileSize = 32
display.HolePrediction = 0
Render(view)
SaveScreenshot(os.path.join(args.out, "hybrid_settings.png"), view, ImageResolution=list(args.size))
statistics_settings = frame_statistics()
display.SlabSteps = args.slab_steps
display.TileSize = 64
display.HolePrediction = 1

# The reconstruction filter's properties reach the mapper too.
display.ReconstructionFilter = "Fixed"
display.ReconstructionFilterWeight = 0.2
Render(view)
statistics_filter = frame_statistics()
display.ReconstructionFilter = "Off"
display.ReconstructionFilterWeight = 0.25

# And CPUCompositing (it only applies to coarse ray grids: at a still render's ray per pixel the
# slab pass draws, whatever its setting).
display.CPUCompositing = "Always"
Render(view)
statistics_cpu = frame_statistics()
display.CPUCompositing = "Automatic"

# Interactive renders (a user dragging the view): ParaView raises the render window's desired
# update rate, the volume is allotted less time, and the representation's mapper (the VTK
# plugin's, AutoAdjustSampleDistances on) thins its rays when a frame does not fit; a still
# render casts a ray per pixel again. A large view, so that a frame has something to save.
view.ViewSize = [1024, 1024]
Render(view)
pose = (camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp())
statistics_interactive = []
for _ in range(8):
    camera.Azimuth(3)
    view.InteractiveRender()
    statistics_interactive.append(frame_statistics())
view.StillRender()
statistics_still_after = frame_statistics()
view.ViewSize = list(args.size)
camera.SetPosition(*pose[0])
camera.SetFocalPoint(*pose[1])
camera.SetViewUp(*pose[2])

display.SetRepresentationType("Volume")
Render(view)
SaveScreenshot(os.path.join(args.out, "volume.png"), view, ImageResolution=list(args.size))

# Shaded, both representations: gradients near a piece's boundary need the next piece's voxels.
display.Shade = 1
Render(view)
SaveScreenshot(os.path.join(args.out, "volume_shaded.png"), view, ImageResolution=list(args.size))
display.SetRepresentationType("Hybrid Ray Cast")
Render(view)
SaveScreenshot(os.path.join(args.out, "hybrid_shaded.png"), view, ImageResolution=list(args.size))
statistics_shaded = frame_statistics()

process_module = servermanager.vtkProcessModule.GetProcessModule()
with open(os.path.join(args.out, "run.json"), "w") as out:
    json.dump({
        "ranks": process_module.GetNumberOfLocalPartitions(),
        "extent": list(info.GetExtent()),
        "ghost_cells": bool(args.ghost_cells),
        "cell_arrays": list(source.CellData.keys()),
        "statistics": statistics,
        "statistics_settings": statistics_settings,
        "statistics_filter": statistics_filter,
        "statistics_cpu": statistics_cpu,
        "statistics_interactive": statistics_interactive,
        "statistics_still_after": statistics_still_after,
        "statistics_shaded": statistics_shaded,
    }, out, indent=1)
