# C++ tests of HybridVR::RenderingTools. TestHybridFloatCapture needs an OpenGL window (SKIP, 125,
# where none works); the others need none.
find_package(OpenImageIO CONFIG REQUIRED)
include("${CMAKE_CURRENT_SOURCE_DIR}/../../../OIIO/FixOpenImageIOTarget.cmake")

set(_tools_test_libraries HybridVR::RenderingTools VTK::CommonCore VTK::CommonDataModel
  VTK::RenderingCore)
foreach (_test IN ITEMS TestHybridTransferFunction TestHybridVolumeStatistics)
  hybridvr_add_cxx_test(NAME ${_test} SOURCES ${_test}.cxx
    LIBRARIES ${_tools_test_libraries} LABELS tools TIMEOUT 60)
endforeach ()

hybridvr_add_cxx_test(NAME TestHybridImageFormats SOURCES TestHybridImageFormats.cxx
  LIBRARIES ${_tools_test_libraries} HybridVR::IOOIIO OpenImageIO::OpenImageIO
  LABELS tools oiio TIMEOUT 120)

hybridvr_add_cxx_test(NAME TestHybridFloatCapture SOURCES TestHybridFloatCapture.cxx
  LIBRARIES ${_tools_test_libraries} HybridVR::RenderingScene HybridVR::RenderingHeadless
    HybridVR::IOOIIO VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
  LABELS tools gl TIMEOUT 120)
vtk_module_autoinit(TARGETS TestHybridFloatCapture
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

