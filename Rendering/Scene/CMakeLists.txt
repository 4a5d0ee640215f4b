# HybridVR::RenderingScene: the scene file (DESIGN.md section 4) -> VTK objects.
find_package(nlohmann_json 3 REQUIRED)

vtk_module_add_module(HybridVR::RenderingScene
  CLASSES
    vtkHybridScene)

# The JSON parser is an implementation detail: it never appears in a public header.
vtk_module_link(HybridVR::RenderingScene
  PRIVATE
    nlohmann_json::nlohmann_json)
