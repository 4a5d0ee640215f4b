# The ParaView plugin's own configuration: the same Rendering/ and Plugin/VTK sources, built
# against ParaView's bundled VTK (Debian 12: ParaView 5.11, VTK 9.2), plus the plugin's module.
# The main build configures and builds this as an external project when it finds ParaView
# (see hybridvrParaView.cmake); by hand:
#   cmake -S Plugin/ParaView -B build-paraview -G Ninja \
#     -DParaView_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11 \
#     -DVTK_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk \
#     -DCMAKE_PROJECT_INCLUDE_BEFORE=$PWD/Utilities/paraview-nopython-stub.cmake \
#     -DHYBRIDVR_PARAVIEW_PYTHON_ROOT=<python3-paraview unpacked: unpack-python3-paraview.sh DIR>
#   cmake --build build-paraview
# The plugin is then build-paraview/lib/paraview-5.11/plugins/HybridRayCast/HybridRayCast.so.
cmake_minimum_required(VERSION 3.16)
project(hybridvrParaView VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
include(GNUInstallDirs)
set(BUILD_SHARED_LIBS ON)
# The plugin folder (the plugin and its module libraries) can be copied anywhere, e.g. to the
# nodes of a cluster: the libraries find each other through $ORIGIN.
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

# ParaView's VTK::Python target links Python3::Module, whatever the plugin uses.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
# Only the components the plugin needs: the full set also wants Qt's development files.
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager RemotingViews)
message(STATUS "hybridvr ParaView plugin: ParaView ${ParaView_VERSION}, VTK ${VTK_VERSION}")
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/hybridvrParaViewHierarchy.cmake")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

paraview_plugin_scan(
  PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/HybridRayCast/paraview.plugin"
  PROVIDES_PLUGINS  hybridvr_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  RUNTIME_DESTINATION  "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION  "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS              ${hybridvr_plugins})
