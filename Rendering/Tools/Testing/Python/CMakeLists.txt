# Python tests of HybridVR::RenderingTools: the wrapped classes, bad input included.
hybridvr_add_python_test(NAME PythonHybridTools
  FILE   "${CMAKE_CURRENT_SOURCE_DIR}/test_tools.py"
  LABELS tools
  TIMEOUT 60)
