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
add_executable(hybridvr-benchmark hybridvrBenchmark.cxx)
target_link_libraries(hybridvr-benchmark
  PRIVATE
    ${_hybridvr_benchmark_modules}
    VTK::CommonCore
    VTK::CommonDataModel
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

# Smoke test: a tiny synthetic scene, two configurations, rows present and errors finite, then
# the report of benchmark.py over those rows. No timing assertions.
hybridvr_add_python_test(
  NAME    TestHybridBenchmarkSmoke
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_benchmark_smoke.py"
  LABELS  bench
  TIMEOUT 90)
if (TEST TestHybridBenchmarkSmoke) # not there without the Python wrapping
  set_property(TEST TestHybridBenchmarkSmoke APPEND PROPERTY ENVIRONMENT
    "HYBRIDVR_BENCHMARK=$<TARGET_FILE:hybridvr-benchmark>")
endif ()
