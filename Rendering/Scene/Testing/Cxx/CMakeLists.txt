# C++ tests of HybridVR::RenderingScene.
hybridvr_add_cxx_test(
  NAME      TestHybridScene
  SOURCES   TestHybridScene.cxx
  LIBRARIES HybridVR::RenderingScene
            VTK::CommonCore VTK::CommonDataModel VTK::CommonMath
            VTK::IOImage VTK::IOLegacy VTK::IOXML
            VTK::RenderingCore VTK::RenderingVolume VTK::RenderingVolumeOpenGL2
  LABELS    scene
  TIMEOUT   60)
# vtkGPUVolumeRayCastMapper::New() needs the OpenGL override registered.
vtk_module_autoinit(TARGETS TestHybridScene MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

