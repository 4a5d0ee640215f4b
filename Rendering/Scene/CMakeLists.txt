# HybridVR::RenderingScene: the scene file (format: README.md) -> VTK objects, and the set-up that
# the programs share (vtkHybridRenderSetup, vtkHybridOutputWindow).
#
#   vtkHybridSceneParser    JSON text -> vtkHybridSceneDescription (checked, defaults applied)
#   vtkHybridVolumeReader   a volume file -> vtkImageData, with the VTK reader of its format
#   vtkHybridScene          parser + reader -> volume, property, camera, mapper configuration
#   vtkHybridRenderSetup    a mapper by name, its sampling, the reference integrator, the window
#   vtkHybridOutputWindow   VTK's messages collected as one-line errors and a log
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED) # vtkHybridVolumeReader reads NIfTI headers (.nii.gz) itself

vtk_module_add_module(HybridVR::RenderingScene
  CLASSES
    vtkHybridOutputWindow
    vtkHybridRenderSetup
    vtkHybridScene
    vtkHybridVolumeReader
  NOWRAP_CLASSES
    vtkHybridSceneParser
  HEADERS
    vtkHybridSceneDescription.h
  PRIVATE_HEADERS
    vtkHybridSceneFiles.h
    vtkHybridSceneStrings.h)

# The JSON parser is an implementation detail: it never appears in a public header.
vtk_module_link(HybridVR::RenderingScene
  PRIVATE
    nlohmann_json::nlohmann_json
    ZLIB::ZLIB)
