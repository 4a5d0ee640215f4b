set(_hybrid_cases composite nearest mip minip average additive shading gradient-opacity
  scalar-types parallel inside cropping clipping geometry transforms multi-resize extremes
  bad-input)
foreach (_case IN LISTS _hybrid_cases)
  hybridvr_add_cxx_test(NAME TestHybridVolumeRayCastMapper-${_case}
    TARGET TestHybridVolumeRayCastMapper
    ARGS ${_case}
    SOURCES TestHybridVolumeRayCastMapper.cxx
    LIBRARIES HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless
      VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::FiltersSources VTK::TestingCore
    LABELS mapper)
endforeach ()
