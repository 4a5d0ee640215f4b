# Tests of the hybridvr Python package's scripting layer (hybridvr.simple). It renders: where no
# OpenGL window backend works the whole test reports SKIP (exit 125).
hybridvr_add_python_test(NAME PythonHybridSimple
  FILE   "${CMAKE_CURRENT_SOURCE_DIR}/test_simple.py"
  LABELS python simple
  TIMEOUT 300)
set_tests_properties(PythonHybridSimple PROPERTIES SKIP_RETURN_CODE 125)

