# Tests of HybridVR::RenderingScene and of the hybridvr command-line program.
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

# The CLI test renders: it needs the hybridvr program and a working OpenGL window backend
# (the window factory's default: GLX where a display answers, else EGL).
hybridvr_add_python_test(
  NAME    TestHybridVRCLI
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py"
  LABELS  scene;cli
  TIMEOUT 300)
