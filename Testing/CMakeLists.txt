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

# In a sanitizer build, the hybridvr program as C++ processes of ctest, so that its leaks are
# checked too (Python tests, test_cli.py included, do not check leaks: hybridvrTesting.cmake).
# A render of a real volume with each mapper, and three bad inputs that must end in the CLI's
# one-line error (exit 1), not in a sanitizer report (ASan/UBSan stop with their own status,
# LeakSanitizer exits with 23).
if (HYBRIDVR_SANITIZE AND TARGET hybridvr)
  set(_dir "${CMAKE_BINARY_DIR}/Testing/Sanitizers")
  file(MAKE_DIRECTORY "${_dir}")
  set(_volume "${HYBRIDVR_DATA_DIR}/brainsmall.vti")
  file(WRITE "${_dir}/render.json" "{\"volume\": {\"file\": \"${_volume}\"},
  \"transfer_function\": {\"opacity\": [[0, 0], [40, 0], [120, 0.3], [255, 0.9]]},
  \"image\": {\"width\": 48, \"height\": 48}, \"sampling\": {\"sample_distance\": 1.0}}\n")
  file(WRITE "${_dir}/missing-volume.json" "{\"volume\": {\"file\": \"no-such-volume.vti\"}}\n")
  file(WRITE "${_dir}/unknown-key.json" "{\"volume\": {\"file\": \"${_volume}\"}, \"colour\": 1}\n")
  file(WRITE "${_dir}/bad-json.json" "{\"volume\": {\"file\": \n")
  set(_run "\"$1\" render \"$2\" --output \"$3\"; rc=$?; echo \"exit $rc\"; [ $rc -eq $4 ]")
  foreach (_mapper IN ITEMS hybrid vtk-gpu reference)
    add_test(NAME SanitizerCLI-render-${_mapper}
      COMMAND bash -c "[ -f \"${_volume}\" ] || { echo \"SKIP: ${_volume} is missing\"; exit 125; }; \"$1\" render \"$2\" --output \"$3\" --mapper ${_mapper}"
        _ $<TARGET_FILE:hybridvr> "${_dir}/render.json" "${_dir}/render-${_mapper}.png")
  endforeach ()
  foreach (_bad IN ITEMS missing-volume unknown-key bad-json)
    add_test(NAME SanitizerCLI-${_bad}
      COMMAND bash -c "${_run}" _ $<TARGET_FILE:hybridvr> "${_dir}/${_bad}.json"
        "${_dir}/${_bad}.png" 1)
  endforeach ()
  get_property(_tests DIRECTORY PROPERTY TESTS)
  list(FILTER _tests INCLUDE REGEX "^SanitizerCLI-")
  set_tests_properties(${_tests} PROPERTIES
    ENVIRONMENT "${_hybridvr_test_env}" SKIP_RETURN_CODE 125 TIMEOUT 600 LABELS "sanitizer;cli")
endif ()
