# C++ tests of HybridVR::RenderingHeadless. Each case is its own ctest (one executable, the case as
# its argument); a backend that this machine lacks is reported as skipped (exit 125,
# "SKIP: reason"), never as passed.

set(_headless_libraries
  HybridVR::RenderingHeadless
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::RenderingCore
  VTK::RenderingOpenGL2)

# _headless_add_cases(NAME <Test> SOURCE <file> LIBRARIES ... CASES <case>...): tests
# <Test>-<case>, all running the executable <Test> with <case> as its argument.
function (_headless_add_cases)
  cmake_parse_arguments(_h "" "NAME;SOURCE" "LIBRARIES;CASES" ${ARGN})
  list(GET _h_CASES 0 _first)
  set(_target "${_h_NAME}-${_first}")
  hybridvr_add_cxx_test(NAME ${_target}
    SOURCES "${_h_SOURCE}"
    LIBRARIES ${_h_LIBRARIES}
    ARGS ${_first}
    LABELS headless
    TIMEOUT 120)
  set_target_properties(${_target} PROPERTIES OUTPUT_NAME ${_h_NAME})
  vtk_module_autoinit(TARGETS ${_target} MODULES VTK::RenderingOpenGL2)
  foreach (_case IN LISTS _h_CASES)
    if (_case STREQUAL _first)
      continue ()
    endif ()
    add_test(NAME ${_h_NAME}-${_case} COMMAND ${_target} ${_case})
    foreach (_property IN ITEMS ENVIRONMENT SKIP_RETURN_CODE TIMEOUT LABELS)
      get_test_property(${_target} ${_property} _value)
      set_tests_properties(${_h_NAME}-${_case} PROPERTIES ${_property} "${_value}")
    endforeach ()
  endforeach ()
  set(_headless_last_target ${_target} PARENT_SCOPE)
endfunction ()

# The window, on each EGL platform.
_headless_add_cases(NAME TestHybridEGLRenderWindow
  SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/TestHybridEGLRenderWindow.cxx"
  LIBRARIES ${_headless_libraries}
  CASES device surfaceless)

# The factory. The glx case starts an Xvfb of its own (skipped where Xvfb is not installed).
_headless_add_cases(NAME TestHybridRenderWindowFactory
  SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/TestHybridRenderWindowFactory.cxx"
  LIBRARIES ${_headless_libraries}
  CASES auto egl env unknown osmesa glx nothing-works)
find_package(X11 QUIET)
if (TARGET X11::X11)
  target_link_libraries(${_headless_last_target} PRIVATE X11::X11)
  target_compile_definitions(${_headless_last_target} PRIVATE HYBRIDVR_TEST_HAVE_X11=1)
endif ()

# vtkGPUVolumeRayCastMapper in the EGL window.
hybridvr_add_cxx_test(NAME TestHybridEGLVolume
  SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/TestHybridEGLVolume.cxx"
  LIBRARIES ${_headless_libraries} VTK::ImagingCore VTK::RenderingVolume
    VTK::RenderingVolumeOpenGL2
  LABELS headless
  TIMEOUT 120)
vtk_module_autoinit(TARGETS TestHybridEGLVolume
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

