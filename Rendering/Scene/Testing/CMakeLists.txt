# Every module's tests have one layout: Testing/Cxx (C++ tests and their helpers),
# Testing/Python (pytest files); baselines are in Testing/Data/Baseline at the top.
add_subdirectory(Cxx)
if (HYBRIDVR_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()

# A short libFuzzer run of the scene parser and the volume readers: the seed corpus replayed
# (every input that ever crashed them is in it), then 4,000 inputs per target from a fixed seed
# and a fresh corpus, so that the run is the same on every machine (a run bounded by time
# explores more on a faster one, and a CI run found a crash this machine's run had not reached).
# In a fuzz build of its own under this build folder. Needs clang-14 and libclang-rt-14-dev
# (Utilities/setup.sh installs them); SKIP (exit 125) where they are missing.
add_test(NAME TestHybridSceneFuzzShort
  COMMAND sh -c "rm -rf \"$1\" && exec bash \"$0\" --runs 4000 --seconds 900 --seed 1 --build \"$2\" --out \"$1\""
    "${HYBRIDVR_SOURCE_DIR}/Testing/Fuzz/run_fuzzers.sh" "${HYBRIDVR_TEMP_DIR}/fuzz"
    "${CMAKE_BINARY_DIR}/Testing/FuzzBuild")
set_tests_properties(TestHybridSceneFuzzShort PROPERTIES
  SKIP_RETURN_CODE 125
  TIMEOUT 1200
  LABELS "scene;fuzz")
