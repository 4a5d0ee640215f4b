# C++ tests of HybridVR::TestingRendering (the regression check). The image helpers are those of
# HybridVR::IOOIIO's tests.
hybridvr_add_cxx_test(NAME TestHybridImageRegression
  SOURCES   TestHybridImageRegression.cxx
  LIBRARIES HybridVR::TestingRendering HybridVR::IOOIIO VTK::CommonDataModel
  LABELS    oiio
  TIMEOUT   60)
target_include_directories(TestHybridImageRegression
  PRIVATE "${HYBRIDVR_SOURCE_DIR}/Rendering/OIIO/Testing/Cxx")
