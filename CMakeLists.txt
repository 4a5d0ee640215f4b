cmake_minimum_required(VERSION 3.16)
project(hybridvr VERSION 0.1.0 LANGUAGES C CXX)

# hybridvr: hybrid CPU/GPU volumetric ray casting for VTK.
# Builds against Debian 12's VTK 9.1 (libvtk9-dev) and ParaView 5.11's VTK 9.2.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)

# Debian's python3-vtk9 is built for the system interpreter.
if (NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter matching VTK's wrapping")
endif ()

option(HYBRIDVR_WRAP_PYTHON "Wrap the hybridvr modules for Python" ON)
option(BUILD_SHARED_LIBS "Build shared libraries (needed by the Python wrapping and plugins)" ON)

set(HYBRIDVR_VTK_COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonSystem CommonTransforms
  RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
  IOImage IOXML IOLegacy FiltersCore ImagingCore)
# The interactive example's window also needs InteractionStyle (its dependencies bring MPI's
# targets) and RenderingUI.
find_package(VTK REQUIRED COMPONENTS ${HYBRIDVR_VTK_COMPONENTS}
  OPTIONAL_COMPONENTS InteractionStyle RenderingUI)
message(STATUS "hybridvr: VTK ${VTK_VERSION}")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# Installed, the programs and libraries find hybridvr's libraries relative to themselves (any
# prefix, no LD_LIBRARY_PATH); the Python modules get theirs from vtk_module_wrap_python.
file(RELATIVE_PATH _hybridvr_bin_to_lib
  "/prefix/${CMAKE_INSTALL_BINDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_INSTALL_RPATH "$ORIGIN" "$ORIGIN/${_hybridvr_bin_to_lib}")

set(HYBRIDVR_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
set(HYBRIDVR_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH "Where Utilities/prepare_data.py puts the real volumes")

file(GLOB _hybridvr_module_files
  "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/*/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/Testing/*/vtk.module")
# The object-factory plugin's classes (Plugin/VTK); the ParaView plugin's modules need ParaView
# and are built by a configuration of their own (Plugin/ParaView).
list(APPEND _hybridvr_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/VTK/vtk.module")

vtk_module_scan(
  MODULE_FILES        ${_hybridvr_module_files}
  REQUEST_MODULES     ${_hybridvr_module_files}
  PROVIDES_MODULES    hybridvr_modules
  ENABLE_TESTS        OFF
  WANT_BY_DEFAULT     ON
  HIDE_MODULES_FROM_CACHE ON)

# Debian's VTK exports absolute destinations; the module system wants relative ones.
vtk_module_build(
  MODULES               ${hybridvr_modules}
  INSTALL_EXPORT        hybridvr
  PACKAGE               hybridvr
  CMAKE_DESTINATION     "${CMAKE_INSTALL_LIBDIR}/cmake/hybridvr"
  LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  ARCHIVE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME_DESTINATION   "${CMAKE_INSTALL_BINDIR}"
  HEADERS_DESTINATION   "${CMAKE_INSTALL_INCLUDEDIR}/hybridvr"
  HIERARCHY_DESTINATION "${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/hybridvr"
  VERSION               "${PROJECT_VERSION}"
  SOVERSION             "1"
  USE_EXTERNAL          OFF
  ENABLE_WRAPPING       ${HYBRIDVR_WRAP_PYTHON})

if (HYBRIDVR_WRAP_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
  vtk_module_python_default_destination(HYBRIDVR_PYTHON_DESTINATION)
  vtk_module_wrap_python(
    MODULES               ${hybridvr_modules}
    TARGET                hybridvr::python
    PYTHON_PACKAGE        "hybridvr"
    MODULE_DESTINATION    "${HYBRIDVR_PYTHON_DESTINATION}"
    CMAKE_DESTINATION     "${CMAKE_INSTALL_LIBDIR}/cmake/hybridvr"
    LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
    INSTALL_EXPORT        hybridvrPython
    BUILD_STATIC          OFF
    INSTALL_HEADERS       OFF)
  set(HYBRIDVR_PYTHON_DIR "${CMAKE_BINARY_DIR}/${HYBRIDVR_PYTHON_DESTINATION}")
  # The package's __init__.py is ours: it imports every wrapped module.
  foreach (_py IN ITEMS __init__.py simple.py testing.py)
    configure_file("${CMAKE_CURRENT_SOURCE_DIR}/Rendering/Python/hybridvr/${_py}"
      "${HYBRIDVR_PYTHON_DIR}/hybridvr/${_py}" COPYONLY)
    install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/Python/hybridvr/${_py}"
      DESTINATION "${HYBRIDVR_PYTHON_DESTINATION}/hybridvr")
  endforeach ()
endif ()

include("${CMAKE_CURRENT_SOURCE_DIR}/CMake/hybridvrInstall.cmake")

add_subdirectory(Rendering/Scene/CLI)
# libFuzzer targets (clang only, off by default): Testing/Fuzz/README.md.
option(HYBRIDVR_BUILD_FUZZERS "Build the libFuzzer targets of the scene layer (clang)" OFF)
if (HYBRIDVR_BUILD_FUZZERS)
  add_subdirectory(Testing/Fuzz)
endif ()
add_subdirectory(Plugin)
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
add_subdirectory(Examples)
