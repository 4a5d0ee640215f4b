# Helpers every test directory of the project uses.
#
#   hybridvr_add_cxx_test(NAME <TestClassName> SOURCES <files...> LIBRARIES <targets...>
#                         [TARGET <executable>] [ARGS <args...>] [LABELS <labels...>] [TIMEOUT <s>])
#     TARGET: the executable (default NAME); several tests may share one, each with its ARGS.
#   hybridvr_add_python_test(NAME <name> FILE <test_file.py> [LABELS ...] [TIMEOUT <s>])
#
# Every test sees HYBRIDVR_SOURCE_DIR, HYBRIDVR_BINARY_DIR, HYBRIDVR_DATA_DIR,
# HYBRIDVR_BASELINE_DIR and HYBRIDVR_TEMP_DIR (where images a test writes go, to be looked at).
# A test that cannot run on this machine (a backend that is missing) is reported by ctest as
# skipped, never as passed, through SKIP_RETURN_CODE 125 alone (no SKIP_REGULAR_EXPRESSION, which
# would turn a failing test that printed the word into a skip):
# - C++: the test prints a line that starts with "SKIP:" and exits with 125;
# - Python: the pytest file runs through Testing/CMake/hybridvr_pytest.py, which exits with 125
#   only when nothing failed and some test (or the whole file) was skipped, and lists the skips
#   with their reasons. A file with one skipped test among passing ones is therefore "skipped":
#   ctest's verdict never claims that a test ran when it did not.

# Cache entries (INTERNAL), not plain variables: plain ones would be seen only below Testing/,
# and the tests registered elsewhere (Examples/) would get empty paths: an example wrote its
# image to "/" and the Python example skipped its real-volume test for want of the data folder.
set(HYBRIDVR_BASELINE_DIR "${HYBRIDVR_SOURCE_DIR}/Testing/Data/Baseline" CACHE INTERNAL
  "Baseline images of every test")
set(HYBRIDVR_TEMP_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary" CACHE INTERNAL
  "Where the tests write their images")
file(MAKE_DIRECTORY "${HYBRIDVR_TEMP_DIR}")

set(_hybridvr_test_env
  "HYBRIDVR_SOURCE_DIR=${HYBRIDVR_SOURCE_DIR}"
  "HYBRIDVR_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "HYBRIDVR_DATA_DIR=${HYBRIDVR_DATA_DIR}"
  "HYBRIDVR_BASELINE_DIR=${HYBRIDVR_BASELINE_DIR}"
  "HYBRIDVR_TEMP_DIR=${HYBRIDVR_TEMP_DIR}"
  "HYBRIDVR_CLI=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/hybridvr")
set(_hybridvr_test_env "${_hybridvr_test_env}" CACHE INTERNAL "Environment of every test")

function (hybridvr_add_cxx_test)
  cmake_parse_arguments(_t "" "NAME;TARGET;TIMEOUT" "SOURCES;LIBRARIES;ARGS;LABELS" ${ARGN})
  if (NOT _t_TARGET)
    set(_t_TARGET ${_t_NAME})
  endif ()
  if (NOT TARGET ${_t_TARGET})
    add_executable(${_t_TARGET} ${_t_SOURCES})
    target_link_libraries(${_t_TARGET} PRIVATE ${_t_LIBRARIES})
    set_target_properties(${_t_TARGET} PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/bin")
  endif ()
  add_test(NAME ${_t_NAME} COMMAND ${_t_TARGET} ${_t_ARGS})
  if (NOT _t_TIMEOUT)
    set(_t_TIMEOUT 300)
  endif ()
  set_tests_properties(${_t_NAME} PROPERTIES
    ENVIRONMENT "${_hybridvr_test_env}"
    SKIP_RETURN_CODE 125
    TIMEOUT ${_t_TIMEOUT}
    LABELS "cxx;${_t_LABELS}")
endfunction ()

function (hybridvr_add_python_test)
  cmake_parse_arguments(_t "" "NAME;FILE;TIMEOUT" "LABELS" ${ARGN})
  if (NOT HYBRIDVR_WRAP_PYTHON)
    return ()
  endif ()
  if (NOT _t_TIMEOUT)
    set(_t_TIMEOUT 300)
  endif ()
  add_test(NAME ${_t_NAME}
    COMMAND ${Python3_EXECUTABLE} "${HYBRIDVR_SOURCE_DIR}/Testing/CMake/hybridvr_pytest.py"
      "${_t_FILE}")
  set_tests_properties(${_t_NAME} PROPERTIES
    ENVIRONMENT "${_hybridvr_test_env};PYTHONPATH=${HYBRIDVR_PYTHON_DIR}"
    SKIP_RETURN_CODE 125
    TIMEOUT ${_t_TIMEOUT}
    LABELS "python;${_t_LABELS}")
endfunction ()
