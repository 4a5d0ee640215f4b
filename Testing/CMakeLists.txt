include("${CMAKE_CURRENT_SOURCE_DIR}/CMake/hybridvrTesting.cmake")

# Each module keeps its own tests in <module>/Testing: CMakeLists.txt adds Cxx/ (C++ tests) and
# Python/ (pytest files), each with its CMakeLists.txt; baselines are in Testing/Data/Baseline.
file(GLOB _hybridvr_module_tests
  "${HYBRIDVR_SOURCE_DIR}/Rendering/*/Testing/CMakeLists.txt"
  "${HYBRIDVR_SOURCE_DIR}/Testing/*/Testing/CMakeLists.txt")
foreach (_f IN LISTS _hybridvr_module_tests)
  get_filename_component(_dir "${_f}" DIRECTORY)
  get_filename_component(_mod "${_dir}" DIRECTORY)
  get_filename_component(_name "${_mod}" NAME)
  add_subdirectory("${_dir}" "${CMAKE_BINARY_DIR}/Testing/Modules/${_name}")
endforeach ()

# Programs with tests of their own: the stability suite, the benchmark (its smoke test), the soak.
foreach (_sub IN ITEMS Stability Benchmark Soak)
  if (EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_sub}/CMakeLists.txt")
    add_subdirectory(${_sub})
  endif ()
endforeach ()

# The suite's own verdicts: hybridvr_pytest.py and the skip properties of every test.
hybridvr_add_python_test(NAME TestHybridVRTestVerdicts
  FILE "${CMAKE_CURRENT_SOURCE_DIR}/CMake/test_hybridvr_pytest.py"
  LABELS meta
  TIMEOUT 120)
