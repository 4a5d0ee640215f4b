"""An ordinary VTK Python script: it knows nothing of hybridvr.

Volume renders an image-data file with vtkGPUVolumeRayCastMapper in an off-screen VTK window
and writes a PNG. The plugin tests run it as it is, with and without the object-factory
plugin in VTK_AUTOLOAD_PATH.

    python3 volume_rendering.py input.vti output.png [--two-components] [--frames N]
"""
import argparse

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkImageAppendComponents
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

parser = argparse.ArgumentParser()
parser.add_argument("input")
parser.add_argument("output")
parser.add_argument("--two-components", action="store_true",
                    help="two components: colour from the first, opacity from the second")
parser.add_argument("--frames", type=int, default=2, help="frames rendered, the camera turning")
args = parser.parse_args()

reader = vtkXMLImageDataReader()
reader.SetFileName(args.input)
source = reader
if args.two_components:
    append = vtkImageAppendComponents()
    append.AddInputConnection(reader.GetOutputPort())
    append.AddInputConnection(reader.GetOutputPort())
    source = append

mapper = vtkGPUVolumeRayCastMapper()
mapper.SetInputConnection(source.GetOutputPort())
mapper.SetBlendModeToComposite()

color = vtkColorTransferFunction()
for s, r, g, b in ((0, 0, 0, 0), (60, 0.6, 0.3, 0.2), (130, 1.0, 0.85, 0.7), (255, 1, 1, 1)):
    color.AddRGBPoint(s, r, g, b)
opacity = vtkPiecewiseFunction()
for s, a in ((0, 0.0), (40, 0.0), (90, 0.12), (255, 0.7)):
    opacity.AddPoint(s, a)
prop = vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetInterpolationTypeToLinear()
if args.two_components:
    prop.IndependentComponentsOff()

volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
renderer = vtkRenderer()
renderer.AddVolume(volume)
renderer.SetBackground(0.2, 0.2, 0.25)
window = vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetMultiSamples(0)
window.SetSize(160, 160)
window.AddRenderer(renderer)
renderer.ResetCamera()
renderer.GetActiveCamera().Elevation(-70)
renderer.GetActiveCamera().Zoom(1.6)
renderer.GetActiveCamera().OrthogonalizeViewUp()
for frame in range(args.frames):
    if frame:
        renderer.GetActiveCamera().Azimuth(20)
    renderer.ResetCameraClippingRange()
    window.Render()

grab = vtkWindowToImageFilter()
grab.SetInput(window)
writer = vtkPNGWriter()
writer.SetInputConnection(grab.GetOutputPort())
writer.SetFileName(args.output)
writer.Write()
