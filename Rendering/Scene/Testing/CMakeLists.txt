# Tests of HybridVR::RenderingScene and of the hybridvr command-line program.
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

# The CLI test renders: it needs the hybridvr program and a working OpenGL window backend
# (the window factory's default: GLX where a display answers, else EGL).
hybridvr_add_python_test(
  NAME    TestHybridVRCLI
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py"
  LABELS  scene;cli
  TIMEOUT 300)

# A short libFuzzer run (30 s per target, fixed seed) of the scene parser and the volume readers,
# replaying the seed corpus first (every input that ever crashed them is in it), in a fuzz
# build of its own under this build folder. Needs clang-14 and libclang-rt-14-dev
# (Utilities/setup.sh installs them); SKIP (exit 125) where they are missing.
add_test(NAME TestHybridSceneFuzzShort
  COMMAND bash "${HYBRIDVR_SOURCE_DIR}/Testing/Fuzz/run_fuzzers.sh" --seconds 30 --seed 1
    --build "${CMAKE_BINARY_DIR}/Testing/FuzzBuild" --out "${HYBRIDVR_TEMP_DIR}/fuzz")
set_tests_properties(TestHybridSceneFuzzShort PROPERTIES
  SKIP_RETURN_CODE 125
  TIMEOUT 1200
  LABELS "scene;fuzz")
