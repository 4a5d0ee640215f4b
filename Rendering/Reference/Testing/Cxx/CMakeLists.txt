# C++ tests of HybridVR::RenderingReference: closed-form scenes, convergence, stiff cases.
# One program, one ctest entry per case (the case name is its argument).
set(_ref_cases
  TransferFunctions
  ConstantBox
  ConstantBoxOblique
  Ramp
  TwoLayers
  Convergence
  Stiff
  Blend
  Camera
  Timing)
list(GET _ref_cases 0 _first)
hybridvr_add_cxx_test(NAME TestHybridReferenceIntegrator
  SOURCES   "${CMAKE_CURRENT_SOURCE_DIR}/TestHybridReferenceIntegrator.cxx"
  LIBRARIES HybridVR::RenderingReference VTK::CommonCore VTK::CommonDataModel VTK::CommonMath
            VTK::CommonTransforms VTK::RenderingCore VTK::RenderingVolume
            VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  ARGS      ${_first}
  LABELS    reference
  TIMEOUT   120)
# The OpenGL factories give RenderFromVolume a real vtkGPUVolumeRayCastMapper (no window
# is opened: nothing is rendered through OpenGL).
vtk_module_autoinit(TARGETS TestHybridReferenceIntegrator
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
foreach (_case IN LISTS _ref_cases)
  if (_case STREQUAL _first)
    continue ()
  endif ()
  add_test(NAME TestHybridReferenceIntegrator_${_case}
    COMMAND TestHybridReferenceIntegrator ${_case})
  set_tests_properties(TestHybridReferenceIntegrator_${_case} PROPERTIES
    ENVIRONMENT "${_hybridvr_test_env}"
    SKIP_RETURN_CODE 125
    TIMEOUT 120
    LABELS "cxx;reference")
endforeach ()

