# C++ tests of HybridVR::TestingRendering (the regression check). The image helpers are those of
# HybridVR::IOOIIO's tests (TestOIIOHelpers.h, on every C++ test's include path).
hybridvr_add_cxx_test(NAME TestHybridImageRegression
  SOURCES   TestHybridImageRegression.cxx
  LIBRARIES HybridVR::TestingRendering HybridVR::IOOIIO VTK::CommonDataModel
  LABELS    oiio
  TIMEOUT   60)
