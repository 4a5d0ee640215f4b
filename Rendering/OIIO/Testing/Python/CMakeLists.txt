# Python tests of HybridVR::IOOIIO through the wrapping, and of hybridvr.testing, the Python face
# of the regression check (it calls the wrapped C++).
hybridvr_add_python_test(NAME PythonOIIO
  FILE   "${CMAKE_CURRENT_SOURCE_DIR}/test_oiio.py"
  LABELS oiio
  TIMEOUT 60)
