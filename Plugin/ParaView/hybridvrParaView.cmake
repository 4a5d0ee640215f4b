# The ParaView plugin in the main build. ParaView's VTK (9.2) cannot share a configuration with
# the VTK 9.1 the rest is built against, so the plugin is its own CMake project (this folder's
# CMakeLists.txt), configured and built here as an external project when ParaView 5.11 is
# found. Its tests run from this build's ctest.
#   HYBRIDVR_PARAVIEW_PLUGIN  ON (default): build it when its dependencies are found
#   HYBRIDVR_PARAVIEW_DIR     ParaView's CMake package folder (found when empty)
option(HYBRIDVR_PARAVIEW_PLUGIN "Build the ParaView plugin when ParaView 5.11 is found" ON)
find_path(HYBRIDVR_PARAVIEW_DIR paraview-config.cmake
  HINTS "${ParaView_DIR}"
  PATHS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake" "/usr/lib/cmake"
  PATH_SUFFIXES paraview-5.11
  DOC "ParaView 5.11's CMake package folder (Debian: paraview-dev)")
find_program(HYBRIDVR_PVBATCH pvbatch DOC "ParaView's batch executable (Debian: paraview)")
find_program(HYBRIDVR_MPIEXEC mpiexec DOC "MPI launcher for the distributed test (openmpi-bin)")

set(HYBRIDVR_PARAVIEW_PYTHON_ROOT "${CMAKE_BINARY_DIR}/paraview-python")
set(HYBRIDVR_PARAVIEW_BUILD_DIR "${CMAKE_BINARY_DIR}/paraview")
set(_hybridvr_pv_missing "")
if (NOT HYBRIDVR_PARAVIEW_PLUGIN)
  set(_hybridvr_pv_missing "HYBRIDVR_PARAVIEW_PLUGIN is OFF")
elseif (NOT HYBRIDVR_PARAVIEW_DIR OR NOT EXISTS "${HYBRIDVR_PARAVIEW_DIR}/vtk/vtk-config.cmake")
  set(_hybridvr_pv_missing "ParaView 5.11's CMake package was not found (Debian: apt-get install --no-install-recommends paraview paraview-dev)")
elseif (NOT HYBRIDVR_PVBATCH)
  set(_hybridvr_pv_missing "pvbatch was not found (Debian: paraview)")
else ()
  # Debian ships ParaView's Python modules and its modules' wrapping hierarchy files in
  # python3-paraview, which cannot be installed beside python3-vtk9: unpack it privately.
  execute_process(
    COMMAND sh "${CMAKE_CURRENT_LIST_DIR}/unpack-python3-paraview.sh" "${HYBRIDVR_PARAVIEW_PYTHON_ROOT}"
    RESULT_VARIABLE _hybridvr_unpack
    OUTPUT_VARIABLE _hybridvr_unpack_out
    ERROR_VARIABLE _hybridvr_unpack_out)
  if (NOT _hybridvr_unpack EQUAL 0)
    string(STRIP "${_hybridvr_unpack_out}" _hybridvr_unpack_out)
    set(_hybridvr_pv_missing "python3-paraview could not be unpacked into the build tree: ${_hybridvr_unpack_out}")
  endif ()
endif ()

if (_hybridvr_pv_missing)
  message(STATUS "hybridvr: ParaView plugin: not built: ${_hybridvr_pv_missing}")
  set(HYBRIDVR_PARAVIEW_PLUGIN_BUILT OFF)
  return ()
endif ()
set(HYBRIDVR_PARAVIEW_PLUGIN_BUILT ON)
message(STATUS "hybridvr: ParaView plugin: built in ${HYBRIDVR_PARAVIEW_BUILD_DIR} against ${HYBRIDVR_PARAVIEW_DIR}")

include(ExternalProject)
cmake_host_system_information(RESULT _hybridvr_cores QUERY NUMBER_OF_LOGICAL_CORES)
ExternalProject_Add(hybridvr-paraview-plugin
  SOURCE_DIR "${CMAKE_CURRENT_LIST_DIR}"
  BINARY_DIR "${HYBRIDVR_PARAVIEW_BUILD_DIR}"
  CMAKE_GENERATOR "${CMAKE_GENERATOR}"
  CMAKE_ARGS
    "-DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}"
    "-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}"
    "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DParaView_DIR=${HYBRIDVR_PARAVIEW_DIR}"
    "-DVTK_DIR=${HYBRIDVR_PARAVIEW_DIR}/vtk"
    "-DCMAKE_PROJECT_INCLUDE_BEFORE=${HYBRIDVR_SOURCE_DIR}/Utilities/paraview-nopython-stub.cmake"
    "-DHYBRIDVR_PARAVIEW_PYTHON_ROOT=${HYBRIDVR_PARAVIEW_PYTHON_ROOT}"
    "-DPython3_EXECUTABLE=${Python3_EXECUTABLE}"
  BUILD_COMMAND "${CMAKE_COMMAND}" --build "${HYBRIDVR_PARAVIEW_BUILD_DIR}" --parallel ${_hybridvr_cores}
  BUILD_ALWAYS ON
  INSTALL_COMMAND "")
