# The modules come from three folders: the mapper (Rendering/HybridVolume), the GPU-mapper glue
# with its fallback to VTK's mapper (Plugin/VTK), and the representation (Representation/).
set(_hybridvr_root "${CMAKE_CURRENT_SOURCE_DIR}/../../..")
paraview_add_plugin(HybridRayCast
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES
    HybridVR::RenderingHybridVolume
    HybridVR::PluginVTK
    HybridVR::ParaViewRepresentation
  MODULE_FILES
    "${_hybridvr_root}/Rendering/HybridVolume/vtk.module"
    "${_hybridvr_root}/Plugin/VTK/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  MODULE_ARGS TEST_DIRECTORY_NAME NONE # the modules' tests belong to the main build
  SERVER_MANAGER_XML HybridRayCast.xml
  XML_DOCUMENTATION OFF)
