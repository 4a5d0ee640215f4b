# The benchmark of "error against run time": build/bin/hybridvr-benchmark (C++, one scene, many
# mapper configurations, one window), benchmark.py (all scenes, tables, plot) and a smoke test.
set(_hybridvr_benchmark_modules
  HybridVR::RenderingScene
  HybridVR::RenderingHybridVolume
  HybridVR::RenderingReference
  HybridVR::RenderingHeadless
  HybridVR::IOOIIO)
foreach (_module IN LISTS _hybridvr_benchmark_modules)
  if (NOT TARGET ${_module})
    message(STATUS "hybridvr-benchmark: ${_module} is not built; the benchmark is left out")
    return ()
  endif ()
endforeach ()

find_package(nlohmann_json 3 REQUIRED)
add_executable(hybridvr-benchmark
  hybridvrBenchmark.cxx
  hybridvrBenchmarkConfig.cxx
  hybridvrBenchmarkImages.cxx
  hybridvrBenchmarkPath.cxx
  hybridvrBenchmarkScene.cxx)
target_link_libraries(hybridvr-benchmark
  PRIVATE
    ${_hybridvr_benchmark_modules}
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::IOXML
    VTK::RenderingCore
    VTK::RenderingOpenGL2
    VTK::RenderingVolume
    VTK::RenderingVolumeOpenGL2
    VTK::glew
    VTK::opengl
    nlohmann_json::nlohmann_json)
vtk_module_autoinit(TARGETS hybridvr-benchmark
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 ${_hybridvr_benchmark_modules})
install(TARGETS hybridvr-benchmark RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# Smoke test: a tiny synthetic scene along the orbit, fly-through and static paths, rows per
# round, probes and cached references, the knob table, bad configurations, --interleave, the
# scoring against vtkOIIOImageCompare, then benchmark.py end to end without the vtk 9.7.2 venv
# (its peers skipped, visibly). No timing assertions.
hybridvr_add_python_test(
  NAME    TestHybridBenchmarkSmoke
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_benchmark_smoke.py"
  LABELS  bench
  TIMEOUT 300)
if (TEST TestHybridBenchmarkSmoke) # not there without the Python wrapping
  set_property(TEST TestHybridBenchmarkSmoke APPEND PROPERTY ENVIRONMENT
    "HYBRIDVR_BENCHMARK=$<TARGET_FILE:hybridvr-benchmark>")
  # The vtk 9.7.2 peer (PyPI's wheel in BUILD/bench-venv, made by Utilities/setup_bench.sh, which
  # the test command does not run): skipped (exit 125, "SKIP: ..." in its output) without it.
  add_test(NAME TestHybridBenchmarkPeer
    COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/test_benchmark_peer.py")
  set_tests_properties(TestHybridBenchmarkPeer PROPERTIES
    ENVIRONMENT "${_hybridvr_test_env};PYTHONPATH=${HYBRIDVR_PYTHON_DIR};HYBRIDVR_BENCHMARK=$<TARGET_FILE:hybridvr-benchmark>;HYBRIDVR_PEER_PYTHON=${CMAKE_BINARY_DIR}/bench-venv/bin/python"
    SKIP_RETURN_CODE 125
    TIMEOUT 300
    LABELS "python;bench;peer")
endif ()
