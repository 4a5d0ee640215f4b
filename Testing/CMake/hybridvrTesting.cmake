# Helpers every test directory of the project uses.
#
#   hybridvr_add_cxx_test(NAME <TestClassName> SOURCES <files...> LIBRARIES <targets...>
#                         [TARGET <executable>] [ARGS <args...>] [LABELS <labels...>] [TIMEOUT <s>])
#     TARGET: the executable (default NAME); several tests may share one, each with its ARGS.
#     Every such executable links HybridVR::TestingRendering and sees every module's test
#     helpers (Rendering/*/Testing/Cxx).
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
# The sanitizer build (hybridvrSanitizers.cmake): every test stops at the first ASan or UBSan
# error; C++ processes check for leaks at exit, with the project's suppressions. Python tests
# preload the runtimes (the interpreter is not instrumented and must load them first) and do not
# check leaks: the interpreter leaves the objects it still holds at exit unfreed by design (its
# own, numpy's, OpenImageIO's, VTK's and ours), which LeakSanitizer cannot tell from leaks. The
# programs that Python tests start inherit that; the C++ code they run is leak-checked by the
# C++ tests, and in a sanitizer build the CLI also by tests of its own (Testing/CMakeLists.txt).
# Every test process also preloads hybridvrKeepDriversLoaded.c (see there: Mesa's leaks at
# driver unload, which no suppression can name).
set(_hybridvr_python_env "")
if (HYBRIDVR_SANITIZE)
  if (NOT TARGET hybridvr_keep_drivers_loaded) # this file may be included more than once
    add_library(hybridvr_keep_drivers_loaded MODULE "${CMAKE_CURRENT_LIST_DIR}/hybridvrKeepDriversLoaded.c")
    target_compile_options(hybridvr_keep_drivers_loaded PRIVATE -fno-sanitize=all)
    target_link_options(hybridvr_keep_drivers_loaded PRIVATE -fno-sanitize=all)
    target_link_libraries(hybridvr_keep_drivers_loaded PRIVATE ${CMAKE_DL_LIBS})
    set_target_properties(hybridvr_keep_drivers_loaded PROPERTIES PREFIX ""
      LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  endif ()
  set(_keep "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/hybridvr_keep_drivers_loaded.so")
  # intercept_tls_get_addr=0: the runtime of GCC up to 13 (and LLVM up to 16) takes a dynamic TLS
  # block whose address happens to lie at a certain offset in its page for one with the header
  # of glibc before 2.25, reads a bogus range from it and LeakSanitizer's tracer dies of SIGSEGV
  # at exit ("Tracer caught signal 11", no leak reported: a failed test whose body passed, by
  # chance of the allocation layout; seen in 1 of 3 to 1 of 8 runs of one mapper test, none in
  # 12 with the option). Without the interceptor LeakSanitizer does not scan those blocks, which
  # could only report more leaks, never hide one.
  set(_asan "halt_on_error=1:abort_on_error=0:strict_init_order=1:check_initialization_order=1:detect_stack_use_after_return=0:malloc_context_size=30:verify_asan_link_order=0:intercept_tls_get_addr=0")
  set(HYBRIDVR_SANITIZER_OPTIONS
    "LD_PRELOAD=${_keep}"
    "ASAN_OPTIONS=detect_leaks=1:${_asan}"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:report_error_type=1"
    "LSAN_OPTIONS=suppressions=${HYBRIDVR_SOURCE_DIR}/Testing/CMake/hybridvr-lsan.supp:print_suppressions=0"
    CACHE INTERNAL "Environment of the sanitizer build's tests")
  list(APPEND _hybridvr_test_env ${HYBRIDVR_SANITIZER_OPTIONS})
  # For tests registered without the helpers' environment (Examples/): run.sh sources this
  # before ctest, so they inherit the same options.
  set(_script "# Written by hybridvrTesting.cmake: the sanitizer options of every test.\n")
  foreach (_option IN LISTS HYBRIDVR_SANITIZER_OPTIONS)
    string(APPEND _script "export ${_option}\n")
  endforeach ()
  file(WRITE "${CMAKE_BINARY_DIR}/hybridvr-sanitizer-env.sh" "${_script}")
  set(_preload "")
  foreach (_rt IN ITEMS asan ubsan)
    execute_process(COMMAND "${CMAKE_CXX_COMPILER}" "-print-file-name=lib${_rt}.so"
      OUTPUT_VARIABLE _lib OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_filename_component(_lib "${_lib}" REALPATH)
    list(APPEND _preload "${_lib}")
  endforeach ()
  string(REPLACE ";" ":" _preload "${_preload}")
  # Later entries of ENVIRONMENT win: this ASAN_OPTIONS replaces the C++ one.
  set(_hybridvr_python_env "LD_PRELOAD=${_preload}:${_keep}" "ASAN_OPTIONS=detect_leaks=0:${_asan}")
endif ()
set(_hybridvr_test_env "${_hybridvr_test_env}" CACHE INTERNAL "Environment of every test")
set(_hybridvr_python_env "${_hybridvr_python_env}" CACHE INTERNAL "")

file(GLOB _hybridvr_test_helper_dirs LIST_DIRECTORIES true
  "${HYBRIDVR_SOURCE_DIR}/Rendering/*/Testing/Cxx")

function (hybridvr_add_cxx_test)
  cmake_parse_arguments(_t "" "NAME;TARGET;TIMEOUT" "SOURCES;LIBRARIES;ARGS;LABELS" ${ARGN})
  if (NOT _t_TARGET)
    set(_t_TARGET ${_t_NAME})
  endif ()
  if (NOT TARGET ${_t_TARGET})
    add_executable(${_t_TARGET} ${_t_SOURCES})
    target_link_libraries(${_t_TARGET} PRIVATE ${_t_LIBRARIES})
    # Every C++ test may use the test-only module (the regression check) and the test helpers
    # of every module (Rendering/*/Testing/Cxx/*.h: hybridTestUtilities.h, TestOIIOHelpers.h,
    # ...), as VTK's tests see VTK::TestingCore and VTK::TestingRendering.
    if (TARGET HybridVR::TestingRendering)
      target_link_libraries(${_t_TARGET} PRIVATE HybridVR::TestingRendering)
    endif ()
    target_include_directories(${_t_TARGET} PRIVATE ${_hybridvr_test_helper_dirs})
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
  set(_env ${_hybridvr_test_env} "PYTHONPATH=${HYBRIDVR_PYTHON_DIR}" ${_hybridvr_python_env})
  set_tests_properties(${_t_NAME} PROPERTIES
    ENVIRONMENT "${_env}"
    SKIP_RETURN_CODE 125
    TIMEOUT ${_t_TIMEOUT}
    LABELS "python;${_t_LABELS}")
endfunction ()
