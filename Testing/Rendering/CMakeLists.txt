# HybridVR::TestingRendering: what only tests use, on top of HybridVR::IOOIIO's image comparison
# (as VTK::TestingRendering sits on top of vtkImageDifference). The image I/O library that
# applications link (hybridvrIOOIIO) holds no test code.
vtk_module_add_module(HybridVR::TestingRendering
  CLASSES vtkHybridImageRegression)
