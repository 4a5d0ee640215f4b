# Every module's tests have one layout: Testing/Cxx (C++ tests and their helpers),
# Testing/Python (pytest files); baselines are in Testing/Data/Baseline at the top.
add_subdirectory(Cxx)
if (HYBRIDVR_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()

# A short libFuzzer run (30 s per target, fixed seed) of the scene parser and the volume readers,
# replaying the seed corpus first (every input that ever crashed them is in it), in a fuzz
# build of its own under this build folder. Needs clang-14 and libclang-rt-14-dev
# (Utilities/setup.sh installs them); SKIP (exit 125) where they are missing.
add_test(NAME TestHybridSceneFuzzShort
  COMMAND bash "${HYBRIDVR_SOURCE_DIR}/Testing/Fuzz/run_fuzzers.sh" --seconds 30 --seed 1
    --build "${CMAKE_BINARY_DIR}/Testing/FuzzBuild" --out "${HYBRIDVR_TEMP_DIR}/fuzz")
set_tests_properties(TestHybridSceneFuzzShort PROPERTIES
  SKIP_RETURN_CODE 125
  TIMEOUT 1200
  LABELS "scene;fuzz")
