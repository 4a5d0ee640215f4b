"""Example: a VTK volume-rendering pipeline that switches from vtkGPUVolumeRayCastMapper to
vtkHybridVolumeRayCastMapper by changing one line, rendered headless to an image file.

    /usr/bin/python3 mapper_swap.py [VOLUME.vti|.nii|.nii.gz] [--output=OUT.png] [--vtk-gpu]

Without a volume it renders VTK's Wavelet source; --vtk-gpu renders the same
pipeline with vtkGPUVolumeRayCastMapper, for comparison. Prints the frame statistics.
(hybridvr installed, or PYTHONPATH=<build>/lib/python3/dist-packages; Debian's python3 has VTK.)
"""
import json
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOImage import vtkNIFTIImageReader
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkRenderer, vtkVolume, vtkVolumeProperty
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper

import hybridvr


def main(argv):
    vtk_gpu = "--vtk-gpu" in argv
    output = next((a.split("=", 1)[1] for a in argv if a.startswith("--output=")), "mapper_swap.png")
    args = [a for a in argv[1:] if not a.startswith("--")]
    path = args[0] if args else None
    if path is None:
        source = vtkRTAnalyticSource()
        source.SetWholeExtent(-40, 40, -40, 40, -40, 40)
    elif path.endswith(".vti"):
        source = vtkXMLImageDataReader()
        source.SetFileName(path)
    else:
        source = vtkNIFTIImageReader()
        source.SetFileName(path)
    source.Update()
    if source.GetOutput().GetNumberOfPoints() == 0:
        print("cannot read " + str(path), file=sys.stderr)
        return 1
    lo, hi = source.GetOutput().GetScalarRange()

    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.1, 0.2, 0.6)
    color.AddRGBPoint(lo + 0.6 * (hi - lo), 0.9, 0.5, 0.3)
    color.AddRGBPoint(hi, 1.0, 1.0, 0.9)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(lo + 0.3 * (hi - lo), 0.0)
    opacity.AddPoint(hi, 0.6)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()

    # The one line that differs from a vtkGPUVolumeRayCastMapper pipeline:
    mapper = vtkGPUVolumeRayCastMapper() if vtk_gpu else hybridvr.vtkHybridVolumeRayCastMapper()
    mapper.SetInputConnection(source.GetOutputPort())
    mapper.SetSampleDistance(0.5)
    if not vtk_gpu:
        mapper.SetSlabSteps(32)  # N: samples per ray in the first GPU pass (or AutoBalanceOn())

    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    window = hybridvr.vtkHybridRenderWindowFactory.CreateRenderWindow(None)
    if window is None:
        print(hybridvr.vtkHybridRenderWindowFactory.GetLastError(), file=sys.stderr)
        return 1
    window.SetSize(256, 256)
    window.SetMultiSamples(0)
    window.SetAlphaBitPlanes(1)
    renderer = vtkRenderer()
    renderer.SetBackground(0.1, 0.1, 0.15)
    renderer.SetBackgroundAlpha(0.0)
    renderer.AddVolume(volume)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(30)
    renderer.GetActiveCamera().Elevation(20)
    renderer.ResetCameraClippingRange()
    window.Render()

    capture = hybridvr.vtkHybridWindowCapture()
    capture.SetRenderWindow(window)
    writer = hybridvr.vtkOIIOImageWriter()
    writer.SetFileName(output)
    writer.SetInputConnection(capture.GetOutputPort())
    writer.SetAttribute("hybridvr:mapper", mapper.GetClassName())
    if not writer.Write():
        print(writer.GetErrorMessage(), file=sys.stderr)
        return 1
    print("wrote", output, "(%s)" % mapper.GetClassName())
    if not vtk_gpu:
        stats = json.loads(mapper.GetFrameStatisticsJSON())
        print("rays", stats["rays"], "gpu_samples", stats["gpu_samples"], "passes", stats["passes"])
    window.Finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
