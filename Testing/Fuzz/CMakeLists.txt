# libFuzzer targets of the scene layer (README.md in this folder). Built only with
# -DHYBRIDVR_BUILD_FUZZERS=ON and clang, in a build folder of their own:
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DHYBRIDVR_BUILD_FUZZERS=ON -DHYBRIDVR_WRAP_PYTHON=OFF -DBUILD_TESTING=OFF
#   cmake --build build-fuzz --target hybridvr_fuzzers
#
# Each target compiles the scene sources it fuzzes itself, with -fsanitize=fuzzer,address,
# undefined (coverage-guided there, in our code; VTK's readers run uninstrumented), so that
# building them builds nothing else of the tree. HYBRIDVR_FUZZ_COVERAGE=ON also builds
# *Coverage twins (source-based coverage, no sanitizers) that replay a corpus for llvm-cov.
if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HYBRIDVR_BUILD_FUZZERS needs clang's libFuzzer: configure with "
    "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 (Debian: clang-14, "
    "libclang-rt-14-dev)")
endif ()
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
option(HYBRIDVR_FUZZ_COVERAGE "Also build the fuzz targets with source-based coverage" OFF)

set(_scene "${HYBRIDVR_SOURCE_DIR}/Rendering/Scene")
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -g -O1)
set(_coverage_flags -fsanitize=fuzzer -fprofile-instr-generate -fcoverage-mapping -g -O1)

function (_hybridvr_fuzz_executable target flags sources libraries)
  add_executable(${target} ${sources})
  # The scene sources and the module's generated export header, without its library.
  target_include_directories(${target} PRIVATE "${_scene}" "${CMAKE_BINARY_DIR}/Rendering/Scene")
  target_compile_options(${target} PRIVATE ${flags})
  target_link_options(${target} PRIVATE ${flags})
  target_link_libraries(${target} PRIVATE ${libraries})
  set_target_properties(${target} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/Fuzz")
  add_dependencies(hybridvr_fuzzers ${target})
endfunction ()

function (hybridvr_add_fuzzer name)
  cmake_parse_arguments(_f "" "" "SOURCES;LIBRARIES" ${ARGN})
  _hybridvr_fuzz_executable(${name} "${_fuzz_flags}" "${_f_SOURCES}" "${_f_LIBRARIES}")
  if (HYBRIDVR_FUZZ_COVERAGE)
    _hybridvr_fuzz_executable(${name}Coverage "${_coverage_flags}" "${_f_SOURCES}"
      "${_f_LIBRARIES}")
  endif ()
endfunction ()

add_custom_target(hybridvr_fuzzers)

hybridvr_add_fuzzer(hybridvrFuzzSceneParser
  SOURCES
    hybridvrFuzzSceneParser.cxx
    "${_scene}/vtkHybridSceneParser.cxx"
  LIBRARIES
    VTK::CommonCore VTK::CommonMath VTK::RenderingCore VTK::RenderingVolume
    nlohmann_json::nlohmann_json)

hybridvr_add_fuzzer(hybridvrFuzzVolumeReader
  SOURCES
    hybridvrFuzzVolumeReader.cxx
    "${_scene}/vtkHybridVolumeReader.cxx"
    "${_scene}/vtkHybridOutputWindow.cxx"
  LIBRARIES
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::CommonMisc VTK::IOImage
    VTK::IOLegacy
    VTK::IOXML ZLIB::ZLIB)
