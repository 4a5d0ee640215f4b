# C++ and Python programs a user copies from; each also runs as a test.
add_executable(HybridVolumeRendering Cxx/HybridVolumeRendering.cxx)
target_link_libraries(HybridVolumeRendering PRIVATE
  HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless HybridVR::IOOIIO
  VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::IOXML VTK::IOImage VTK::ImagingCore)

if (BUILD_TESTING)
  add_test(NAME ExampleHybridVolumeRendering-wavelet
    COMMAND HybridVolumeRendering "" "${HYBRIDVR_TEMP_DIR}/ExampleHybridVolumeRendering.png")
  add_test(NAME ExampleHybridVolumeRendering-brainsmall
    COMMAND HybridVolumeRendering "${HYBRIDVR_DATA_DIR}/brainsmall.vti"
      "${HYBRIDVR_TEMP_DIR}/ExampleHybridVolumeRendering_brainsmall.png")
  set_tests_properties(ExampleHybridVolumeRendering-wavelet ExampleHybridVolumeRendering-brainsmall
    PROPERTIES LABELS "examples" TIMEOUT 120 PASS_REGULAR_EXPRESSION "wrote .*\"rays\": [1-9]")
  hybridvr_add_python_test(NAME ExamplePython FILE "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_examples.py"
    LABELS examples)
endif ()
