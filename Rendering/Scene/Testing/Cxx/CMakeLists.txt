# C++ tests of HybridVR::RenderingScene.
# hybridSceneTestData.h writes the volumes the C++ tests read.
set(_scene_test_libraries
  HybridVR::RenderingScene
  VTK::CommonCore VTK::CommonDataModel VTK::CommonMath
  VTK::IOImage VTK::IOLegacy VTK::IOXML
  VTK::RenderingCore VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)

hybridvr_add_cxx_test(
  NAME      TestHybridScene
  SOURCES   TestHybridScene.cxx
  LIBRARIES ${_scene_test_libraries}
  LABELS    scene
  TIMEOUT   60)

hybridvr_add_cxx_test(
  NAME      TestHybridSceneParser
  SOURCES   TestHybridSceneParser.cxx
  LIBRARIES ${_scene_test_libraries}
  LABELS    scene
  TIMEOUT   60)

hybridvr_add_cxx_test(
  NAME      TestHybridVolumeReader
  SOURCES   TestHybridVolumeReader.cxx
  LIBRARIES ${_scene_test_libraries}
  LABELS    scene
  TIMEOUT   60)

hybridvr_add_cxx_test(
  NAME      TestHybridOutputWindow
  SOURCES   TestHybridOutputWindow.cxx
  LIBRARIES HybridVR::RenderingScene VTK::CommonCore
  LABELS    scene
  TIMEOUT   60)

# Makes mappers and a window: it needs a working OpenGL window backend for its last part
# (SKIP, exit 125, where none works).
hybridvr_add_cxx_test(
  NAME      TestHybridRenderSetup
  SOURCES   TestHybridRenderSetup.cxx
  LIBRARIES ${_scene_test_libraries}
            HybridVR::RenderingHeadless HybridVR::RenderingHybridVolume
            HybridVR::RenderingReference VTK::RenderingOpenGL2
  LABELS    scene
  TIMEOUT   60)

# vtkGPUVolumeRayCastMapper::New() needs the OpenGL override registered.
vtk_module_autoinit(TARGETS TestHybridScene TestHybridRenderSetup
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
