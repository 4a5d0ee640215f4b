# HybridVR::RenderingTools: the pieces that the hybridvr command (Rendering/Scene/CLI) and the
# Python scripting layer (hybridvr.simple) share.
#
#   vtkHybridFloatCapture          what a renderer draws, as float32 RGBA (not the 8-bit window)
#   vtkHybridTransferFunction      checked transfer-function points and the named presets
#   vtkHybridVolumeStatistics      dimensions, type, range, histogram, empty space of a volume
#   vtkHybridImageFormats          which OpenImageIO formats write, with float, alpha, animation
#   vtkHybridAnimationWriter       frames to an animated GIF (OpenImageIO) or MP4 (ffmpeg)
vtk_module_find_package(PRIVATE
  PACKAGE     OpenImageIO
  CONFIG_MODE)
include("${CMAKE_CURRENT_SOURCE_DIR}/../OIIO/FixOpenImageIOTarget.cmake")

vtk_module_add_module(HybridVR::RenderingTools
  CLASSES
    vtkHybridAnimationWriter
    vtkHybridFloatCapture
    vtkHybridImageFormats
    vtkHybridTransferFunction
    vtkHybridVolumeStatistics)

vtk_module_link(HybridVR::RenderingTools
  PRIVATE
    OpenImageIO::OpenImageIO)
