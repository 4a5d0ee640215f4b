set(classes
  vtkHybridVolumeRayCastMapper)

set(nowrap_classes
  vtkHybridBrickedScalars
  vtkHybridCPUCompositor
  vtkHybridFrameTimer
  vtkHybridHolePredictor
  vtkHybridMacroCellGrid
  vtkHybridPreIntegrationTable
  vtkHybridRayCastPasses
  vtkHybridRayGenerator
  vtkHybridRayGridGovernor
  vtkHybridScalarVolume
  vtkHybridStageGovernor
  vtkHybridTileCover
  vtkHybridTileScheduler
  vtkHybridTransferFunctionTable)

set(sources
  vtkHybridFrameStatistics.cxx
  vtkHybridLighting.cxx
  vtkHybridShaderComposer.cxx)

set(private_headers
  vtkHybridFrameStatistics.h
  vtkHybridLighting.h
  vtkHybridRayTile.h
  vtkHybridShaderComposer.h)

set(shader_files
  shaders/hybridCompositeFS.glsl
  shaders/hybridGradient.glsl
  shaders/hybridGradientOpacity.glsl
  shaders/hybridShading.glsl
  shaders/hybridHoleFS.glsl
  shaders/hybridHoleVS.glsl
  shaders/hybridIntegrate.glsl
  shaders/hybridRay.glsl
  shaders/hybridSlabFS.glsl)

set(shader_sources)
set(shader_headers)
foreach (shader_file IN LISTS shader_files)
  vtk_encode_string(
    INPUT         "${shader_file}"
    HEADER_OUTPUT shader_header
    SOURCE_OUTPUT shader_source)
  list(APPEND shader_sources "${shader_source}")
  list(APPEND shader_headers "${shader_header}")
endforeach ()

vtk_module_add_module(HybridVR::RenderingHybridVolume
  CLASSES ${classes}
  NOWRAP_CLASSES ${nowrap_classes}
  SOURCES ${sources} ${shader_sources}
  HEADERS ${private_headers}
  PRIVATE_HEADERS ${shader_headers})
