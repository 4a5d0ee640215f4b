# C++ tests of HybridVR::RenderingHybridVolume: each case of TestHybridVolumeRayCastMapper is its
# own ctest (the case is the argument), the baseline images of TestHybridVolumeRayCastMapperBaseline
# likewise.
set(_hybrid_cases composite nearest mip minip average additive shading gradient-opacity
  scalar-types parallel inside cropping clipping geometry transforms multi-resize extremes
  bad-input balance windows pending-gl-error limits shader-source preintegration reconstruction-filter image-sample-distance
  auto-image-sample-distance cpu-compositing initial-choices prediction-nonmonotonic
  nearest-boundaries)
foreach (_case IN LISTS _hybrid_cases)
  hybridvr_add_cxx_test(NAME TestHybridVolumeRayCastMapper-${_case}
    TARGET TestHybridVolumeRayCastMapper
    ARGS ${_case}
    SOURCES TestHybridVolumeRayCastMapper.cxx
    LIBRARIES HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless
      VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::FiltersSources VTK::TestingCore
      VTK::glew VTK::opengl
    LABELS mapper)
endforeach ()

hybridvr_add_cxx_test(NAME TestHybridVolumeRayCastMapper-points
  TARGET TestHybridVolumeRayCastMapper ARGS points LABELS mapper)

foreach (_mode IN ITEMS composite shaded mip)
  hybridvr_add_cxx_test(NAME TestHybridVolumeRayCastMapperBaseline-${_mode}
    TARGET TestHybridVolumeRayCastMapperBaseline
    ARGS ${_mode}
    SOURCES TestHybridVolumeRayCastMapperBaseline.cxx
    LIBRARIES HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless HybridVR::IOOIIO
      HybridVR::TestingRendering VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::IOXML VTK::vtksys
    LABELS mapper baseline)
endforeach ()

# Unit tests of the frame's helpers (no OpenGL).
foreach (_unit IN ITEMS TestHybridStageGovernor TestHybridRayGridGovernor TestHybridPreIntegrationTable
    TestHybridRayGenerator
    TestHybridTileCover
    TestHybridBrickedScalars
    TestHybridScalarVolume)
  hybridvr_add_cxx_test(NAME ${_unit}
    SOURCES ${_unit}.cxx
    LIBRARIES HybridVR::RenderingHybridVolume VTK::RenderingCore VTK::CommonDataModel
    LABELS mapper unit)
endforeach ()

hybridvr_add_cxx_test(NAME TestHybridFrameTimer
  SOURCES TestHybridFrameTimer.cxx
  LIBRARIES HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless
    VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::glew VTK::opengl
  LABELS mapper)
