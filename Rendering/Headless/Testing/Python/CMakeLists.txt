# Python: the factory and the window from the wrapped package.
hybridvr_add_python_test(NAME TestHeadlessPython
  FILE "${CMAKE_CURRENT_SOURCE_DIR}/test_headless.py"
  LABELS headless
  TIMEOUT 120)
