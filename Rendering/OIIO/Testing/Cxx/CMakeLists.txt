# C++ tests of HybridVR::IOOIIO. Only TestHybridWindowCapture needs an OpenGL window (it starts
# its own Xvfb and skips when it cannot).

# The writer test checks the files with OpenImageIO directly.
find_package(OpenImageIO CONFIG REQUIRED)
include("${CMAKE_CURRENT_SOURCE_DIR}/../../FixOpenImageIOTarget.cmake")

hybridvr_add_cxx_test(NAME TestOIIOImageWriter
  SOURCES   TestOIIOImageWriter.cxx
  LIBRARIES HybridVR::IOOIIO VTK::CommonDataModel VTK::ImagingCore OpenImageIO::OpenImageIO
  LABELS    oiio
  TIMEOUT   60)

hybridvr_add_cxx_test(NAME TestOIIOImageCompare
  SOURCES   TestOIIOImageCompare.cxx
  LIBRARIES HybridVR::IOOIIO VTK::CommonDataModel
  LABELS    oiio
  TIMEOUT   60)

hybridvr_add_cxx_test(NAME TestHybridWindowCapture
  SOURCES   TestHybridWindowCapture.cxx
  LIBRARIES HybridVR::IOOIIO HybridVR::TestingRendering VTK::RenderingCore VTK::RenderingOpenGL2
  LABELS    oiio gl
  TIMEOUT   60)
vtk_module_autoinit(TARGETS TestHybridWindowCapture MODULES VTK::RenderingOpenGL2)
