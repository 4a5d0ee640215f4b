# Initial cache of the AddressSanitizer + UndefinedBehaviorSanitizer build of the whole tree:
#
#   cmake -S . -B build-asan -G Ninja -C Testing/CMake/hybridvrSanitizers.cmake
#
# (`bash Utilities/run.sh asan` does this, builds, and runs the whole suite.) Every library,
# program and test of the project is instrumented; VTK, Mesa, OpenImageIO and Python are not
# (Debian's builds), so errors are caught in hybridvr's code and in what it hands to them.
# hybridvrTesting.cmake gives every test the sanitizers' options: ASan and UBSan stop the test
# at the first error (a failed test, with the report on stderr); LeakSanitizer checks every
# process at exit, with the suppressions of hybridvr-lsan.supp (leaks inside Mesa, VTK and
# Python only, each entry explained there). Python tests load the runtimes with LD_PRELOAD
# (the interpreter itself is not instrumented).
set(HYBRIDVR_SANITIZE "address;undefined" CACHE STRING
  "Sanitizers of this build (the tests' environment follows)")
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Optimised, with line numbers in the reports")
set(_hybridvr_sanitize "-fsanitize=address,undefined -fno-omit-frame-pointer")
set(CMAKE_C_FLAGS "${_hybridvr_sanitize}" CACHE STRING "")
set(CMAKE_CXX_FLAGS "${_hybridvr_sanitize}" CACHE STRING "")
set(CMAKE_EXE_LINKER_FLAGS "-fsanitize=address,undefined" CACHE STRING "")
set(CMAKE_SHARED_LINKER_FLAGS "-fsanitize=address,undefined" CACHE STRING "")
set(CMAKE_MODULE_LINKER_FLAGS "-fsanitize=address,undefined" CACHE STRING "")
