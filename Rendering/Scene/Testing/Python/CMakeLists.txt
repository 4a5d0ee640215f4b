# Python tests of the hybridvr command-line program.
# The CLI test renders: it needs the hybridvr program and a working OpenGL window backend
# (the window factory's default: GLX where a display answers, else EGL).
hybridvr_add_python_test(
  NAME    TestHybridVRCLI
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py"
  LABELS  scene;cli
  TIMEOUT 300)

# hybridvr orbit, info and bench, and render's outputs in every format (Rendering/Scene/CLI).
hybridvr_add_python_test(
  NAME    TestHybridVRCommands
  FILE    "${CMAKE_CURRENT_SOURCE_DIR}/test_cli_commands.py"
  LABELS  scene;cli
  TIMEOUT 600)
