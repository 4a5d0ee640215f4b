# Tests of the VTK object-factory plugin.
set(_plugin_cases factory forwarding fallback failure picking lifetime brainsmall)
foreach (_case IN LISTS _plugin_cases)
  hybridvr_add_cxx_test(NAME TestHybridGPUVolumeRayCastMapper-${_case}
    TARGET TestHybridGPUVolumeRayCastMapper
    ARGS ${_case}
    SOURCES Cxx/TestHybridGPUVolumeRayCastMapper.cxx
    LIBRARIES HybridVR::PluginVTK HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless
      HybridVR::IOOIIO VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::IOXML VTK::FiltersSources VTK::vtksys
    LABELS plugin)
endforeach ()

# The unmodified C++ program: VTK only, no hybridvr module.
add_executable(VolumeRenderingProgram Cxx/VolumeRenderingProgram.cxx)
target_link_libraries(VolumeRenderingProgram PRIVATE
  VTK::IOXML VTK::IOImage VTK::RenderingCore VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
  VTK::RenderingOpenGL2)
vtk_module_autoinit(TARGETS VolumeRenderingProgram
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
set_target_properties(VolumeRenderingProgram PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/Testing/bin")

# The unmodified Python script and C++ program, with and without the plugin (under an Xvfb).
hybridvr_add_python_test(NAME PythonVTKObjectFactoryPlugin
  FILE "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_vtk_plugin.py" LABELS plugin)
if (TEST PythonVTKObjectFactoryPlugin)
  set_property(TEST PythonVTKObjectFactoryPlugin APPEND PROPERTY ENVIRONMENT
    "HYBRIDVR_VTK_PLUGIN_DIR=${HYBRIDVR_VTK_PLUGIN_DIR}"
    "HYBRIDVR_VTK_PLUGIN_PROGRAM=$<TARGET_FILE:VolumeRenderingProgram>"
    "PYTEST_ADDOPTS=-s") # the measured numbers in the log, passed or not
endif ()
