# Stability suite (issue "Error against run time", deliverable 3): see README.md.
#
# hybridvr-stability renders one (case, mapper) per process. CTest runs every case with the
# hybrid mapper (label "stability"; these are the suite's verdict) and one test that builds the
# report for all four mappers (label "stability-report"). `cmake --build <build> --target
# stability-report` builds the same report and copies it to Testing/Stability/REPORT.md.
find_package(nlohmann_json 3 REQUIRED)

set(_stability_modules
  HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless HybridVR::RenderingReference
  HybridVR::RenderingScene HybridVR::IOOIIO)
foreach (_m IN LISTS _stability_modules)
  if (NOT TARGET ${_m})
    message(STATUS "hybridvr: stability suite left out (${_m} is not built)")
    return ()
  endif ()
endforeach ()

add_executable(hybridvr-stability hybridvrStability.cxx)
target_link_libraries(hybridvr-stability
  PRIVATE
    ${_stability_modules}
    VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore VTK::RenderingOpenGL2
    VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
    nlohmann_json::nlohmann_json)
set_target_properties(hybridvr-stability PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/bin")

# Keep in step with `hybridvr-stability --list` (the report test checks that they agree).
set(HYBRIDVR_STABILITY_CASES
  opacity-one tiny-opacity-long-ray spacing-1e-6 spacing-1e6 range-float-limits range-negative
  range-width-1e-30 nan-inf-voxels volume-1x1x1 volume-1xNxM volume-2x2x2 volume-larger-than-view
  camera-inside camera-on-boundary grazing-face parallel image-1x1 image-4096 slab-steps-1
  slab-steps-huge all-transparent constant-shading)

# The driver's own watchdog (--timeout) and ctest's; the sanitizer build runs several times
# slower, more so beside other tests on two cores.
set(_stability_timeout 55)
set(_stability_report_run_timeout 60) # per (case, mapper) in the report
set(_stability_report_timeout 300)
if (HYBRIDVR_SANITIZE)
  set(_stability_timeout 275)
  set(_stability_report_run_timeout 300)
  set(_stability_report_timeout 1500)
endif ()
math(EXPR _stability_ctest_timeout "${_stability_timeout} + 5")

set(_stability_out "${CMAKE_BINARY_DIR}/Testing/Stability")
file(MAKE_DIRECTORY "${_stability_out}/hybrid")
foreach (_case IN LISTS HYBRIDVR_STABILITY_CASES)
  hybridvr_add_cxx_test(NAME Stability-${_case}
    TARGET hybridvr-stability
    ARGS --case ${_case} --mapper hybrid --timeout ${_stability_timeout}
      --out "${_stability_out}/hybrid/${_case}.json"
      --write-image "${HYBRIDVR_TEMP_DIR}/Stability-${_case}.exr"
    LABELS stability
    TIMEOUT ${_stability_ctest_timeout})
endforeach ()

string(REPLACE ";" "," _stability_case_csv "${HYBRIDVR_STABILITY_CASES}")
set(_stability_runner
  ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/stability_report.py"
    --driver "$<TARGET_FILE:hybridvr-stability>"
    --work "${_stability_out}/report"
    --report "${_stability_out}/REPORT.md"
    --expect-cases "${_stability_case_csv}"
    --timeout ${_stability_report_run_timeout}
    --jobs 2)
add_test(NAME StabilityReport COMMAND ${_stability_runner})
set_tests_properties(StabilityReport PROPERTIES
  ENVIRONMENT "${_hybridvr_test_env}"
  TIMEOUT ${_stability_report_timeout}
  LABELS "stability-report")

# The documented command that refreshes the committed report in the source tree.
add_custom_target(stability-report
  COMMAND ${_stability_runner} --source-report "${CMAKE_CURRENT_SOURCE_DIR}/REPORT.md"
  DEPENDS hybridvr-stability
  COMMENT "Stability suite: every case x mapper -> ${_stability_out}/REPORT.md and Testing/Stability/REPORT.md"
  USES_TERMINAL)
