# The hybridvr package's tests: Testing/Python (pytest files), as in every module.
if (HYBRIDVR_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()
