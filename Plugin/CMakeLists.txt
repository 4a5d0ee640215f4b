# Plugin/: the two ways into hybridvr for programs that were not written against it.
#   VTK/       the object-factory plugin. Its classes are the module HybridVR::PluginVTK (built
#              with the other modules); here is the loadable library VTK_AUTOLOAD_PATH points at.
#   ParaView/  the ParaView 5.11 plugin: a second CMake configuration of the same sources against
#              ParaView's own VTK, built here as an external project when ParaView is found.

# --- VTK object-factory plugin -------------------------------------------------------------
# One library alone in its folder: VTK tries to load every shared library of each folder in
# VTK_AUTOLOAD_PATH.
set(HYBRIDVR_VTK_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/hybridvr-vtk-plugin")
add_library(hybridvrVTKPlugin MODULE VTK/vtkHybridVolumeFactoryPlugin.cxx)
target_link_libraries(hybridvrVTKPlugin PRIVATE HybridVR::PluginVTK)
set_target_properties(hybridvrVTKPlugin PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${HYBRIDVR_VTK_PLUGIN_DIR}"
  INSTALL_RPATH "$ORIGIN/..")
install(TARGETS hybridvrVTKPlugin
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/hybridvr-vtk-plugin")
message(STATUS "hybridvr: VTK object-factory plugin: VTK_AUTOLOAD_PATH=${HYBRIDVR_VTK_PLUGIN_DIR}")

# --- ParaView plugin ----------------------------------------------------------------------
include(ParaView/hybridvrParaView.cmake) # sets HYBRIDVR_PARAVIEW_PLUGIN_BUILT, says why not

if (BUILD_TESTING)
  include("${HYBRIDVR_SOURCE_DIR}/Testing/CMake/hybridvrTesting.cmake")
  add_subdirectory(VTK/Testing "${CMAKE_BINARY_DIR}/Testing/Plugins/VTK")
  add_subdirectory(ParaView/HybridRayCast/Testing "${CMAKE_BINARY_DIR}/Testing/Plugins/ParaView")
endif ()
