# Python tests of hybridvr.testing's regression check.
hybridvr_add_python_test(NAME PythonHybridImageRegression
  FILE   "${CMAKE_CURRENT_SOURCE_DIR}/test_regression.py"
  LABELS oiio
  TIMEOUT 60)
