# HybridVR::IOOIIO: image files through OpenImageIO (Debian's libopenimageio-dev, 2.4).
# OpenImageIO is a private dependency: no public header of this module includes it.
vtk_module_find_package(PRIVATE
  PACKAGE     OpenImageIO
  CONFIG_MODE)

include("${CMAKE_CURRENT_SOURCE_DIR}/FixOpenImageIOTarget.cmake")

# The regression check of the tests (vtkHybridImageRegression) is in HybridVR::TestingRendering
# (Testing/Rendering), not here: applications link this library.
set(classes
  vtkHybridWindowCapture
  vtkOIIOImageCompare
  vtkOIIOImageReader
  vtkOIIOImageWriter)

set(private_headers
  vtkOIIOImageUtilities.h)

set(sources
  vtkOIIOImageUtilities.cxx)

vtk_module_add_module(HybridVR::IOOIIO
  CLASSES         ${classes}
  SOURCES         ${sources}
  PRIVATE_HEADERS ${private_headers})

vtk_module_link(HybridVR::IOOIIO
  PRIVATE
    OpenImageIO::OpenImageIO)
