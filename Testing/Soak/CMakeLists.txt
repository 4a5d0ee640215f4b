# The soak program (see README.md): build/Testing/bin/hybridvr-soak renders many frames with the
# camera moving, the transfer function edited, the window resized, settings changed and the
# mapper's resources released, and records memory, OpenGL objects and frame time per frame.
# The suite runs a 500-frame version that fails on growth, and the check itself against an
# injected heap leak and an injected GL leak (it must find both).
set(_soak_modules HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless)
foreach (_m IN LISTS _soak_modules)
  if (NOT TARGET ${_m})
    message(STATUS "hybridvr: soak program left out (${_m} is not built)")
    return ()
  endif ()
endforeach ()

add_executable(hybridvr-soak hybridvrSoak.cxx)
target_link_libraries(hybridvr-soak
  PRIVATE
    ${_soak_modules}
    VTK::CommonCore VTK::CommonDataModel VTK::CommonMath VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 VTK::glew VTK::opengl)
set_target_properties(hybridvr-soak PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/bin")

set(_soak_out "${HYBRIDVR_TEMP_DIR}/Soak")
file(MAKE_DIRECTORY "${_soak_out}")
add_test(NAME Soak-500
  COMMAND hybridvr-soak --frames 500 --check --quiet --fixed-stages
    --csv "${_soak_out}/soak-500.csv" --summary "${_soak_out}/soak-500.json")
foreach (_leak IN ITEMS heap gl)
  add_test(NAME Soak-detects-${_leak}-leak
    COMMAND hybridvr-soak --frames 300 --check --quiet --fixed-stages --inject-leak ${_leak}
      --expect-growth)
endforeach ()
set_tests_properties(Soak-500 Soak-detects-heap-leak Soak-detects-gl-leak PROPERTIES
  ENVIRONMENT "${_hybridvr_test_env}"
  SKIP_RETURN_CODE 125
  TIMEOUT 300
  LABELS "soak")

# The long run (not a test): 10,000 frames, its CSV and summary, and the plot of the README.
add_custom_target(soak
  COMMAND hybridvr-soak --frames 10000 --csv "${_soak_out}/soak-10000.csv"
    --summary "${_soak_out}/soak-10000.json"
  COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/soak_plot.py"
    "${_soak_out}/soak-10000.csv" "${CMAKE_CURRENT_SOURCE_DIR}/results/soak.png"
    --summary "${_soak_out}/soak-10000.json"
    --copy-summary "${CMAKE_CURRENT_SOURCE_DIR}/results/soak-10000.json"
  DEPENDS hybridvr-soak
  COMMENT "Soak: 10,000 frames -> ${_soak_out}/soak-10000.csv and Testing/Soak/results/soak.png"
  USES_TERMINAL)
