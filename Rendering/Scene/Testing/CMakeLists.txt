# Every module's tests have one layout: Testing/Cxx (C++ tests and their helpers),
# Testing/Python (pytest files); baselines are in Testing/Data/Baseline at the top.
add_subdirectory(Cxx)
if (HYBRIDVR_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()
