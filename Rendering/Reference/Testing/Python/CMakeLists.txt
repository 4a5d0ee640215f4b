# Python tests of HybridVR::RenderingReference through the wrapping.
hybridvr_add_python_test(NAME PythonHybridReferenceIntegrator
  FILE "${CMAKE_CURRENT_SOURCE_DIR}/test_reference.py"
  LABELS reference)
