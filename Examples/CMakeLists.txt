# The examples a user copies from (Cxx/ is a CMake project of its own: it finds an installed
# hybridvr; here it is built against the build tree), each run as a test the way a user runs it:
# Testing/run_example.py runs the program or script in a folder of its own under
# Testing/Temporary/Examples and checks the pictures it writes. A test that cannot run here (no
# X display for the interactive window and no xvfb-run, no OpenGL at all, a missing volume of
# data/) reports SKIP and is counted as skipped.
add_subdirectory(Cxx)

if (NOT BUILD_TESTING)
  return ()
endif ()

set(_example_out "${CMAKE_BINARY_DIR}/Testing/Temporary/Examples")
set(_example_run "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_example.py")
if (NOT Python3_EXECUTABLE)
  set(_example_run /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_example.py")
endif ()

# hybridvr_add_example(NAME <test> [PYTHON] [DRIVER <run_example options>...] COMMAND <command>...)
function (hybridvr_add_example)
  cmake_parse_arguments(_e "PYTHON" "NAME" "DRIVER;COMMAND" ${ARGN})
  if (_e_PYTHON AND NOT HYBRIDVR_WRAP_PYTHON)
    return ()
  endif ()
  add_test(NAME ${_e_NAME}
    COMMAND ${_example_run} --out "${_example_out}/${_e_NAME}" ${_e_DRIVER} -- ${_e_COMMAND})
  # The suite's environment (in a sanitizer build its options; a Python process also preloads
  # the sanitizer runtimes, which an instrumented module loaded later cannot do for it: see
  # Testing/CMake/hybridvrTesting.cmake).
  set(_env ${HYBRIDVR_SANITIZER_OPTIONS} "HYBRIDVR_DATA_DIR=${HYBRIDVR_DATA_DIR}")
  if (_e_PYTHON)
    list(APPEND _env "PYTHONPATH=${HYBRIDVR_PYTHON_DIR}" ${_hybridvr_python_env})
  endif ()
  set_tests_properties(${_e_NAME} PROPERTIES
    ENVIRONMENT "${_env}" SKIP_RETURN_CODE 125 TIMEOUT 300 LABELS "examples")
endfunction ()

set(_py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(_brainsmall "${HYBRIDVR_DATA_DIR}/brainsmall.vti")

# C++
hybridvr_add_example(NAME ExampleCxxMapperSwap DRIVER --expect swap.png --stdout "\"rays\": [1-9]"
  COMMAND $<TARGET_FILE:MapperSwap> --output swap.png)
hybridvr_add_example(NAME ExampleCxxMapperSwap-vtk-gpu DRIVER --expect swap.png
  --stdout "vtkOpenGLGPUVolumeRayCastMapper" COMMAND $<TARGET_FILE:MapperSwap> --output swap.png --vtk-gpu)
hybridvr_add_example(NAME ExampleCxxMapperSwap-brainsmall DRIVER --require ${_brainsmall}
  --expect brainsmall.png COMMAND $<TARGET_FILE:MapperSwap> ${_brainsmall} --output brainsmall.png)
hybridvr_add_example(NAME ExampleCxxBatchRender
  DRIVER --volume ball.vti --volume ball2.vti --expect out/ball_0.png --expect out/ball_1.png
    --expect out/ball2_1.png
  COMMAND $<TARGET_FILE:BatchRender> --views 2 --size 96 --output-dir out ball.vti ball2.vti)
hybridvr_add_example(NAME ExampleCxxBatchRender-exr
  DRIVER --volume ball.vti --expect out/ball_0.exr
  COMMAND $<TARGET_FILE:BatchRender> --views 1 --size 64 --format exr --output-dir out ball.vti)
hybridvr_add_example(NAME ExampleCxxFlyThrough DRIVER --expect colon.gif --expect frames/frame_002.png
  COMMAND sh -c "mkdir -p frames && exec \"$0\" --frames 6 --size 96 --frames-dir frames colon.gif"
    $<TARGET_FILE:FlyThrough>)
hybridvr_add_example(NAME ExampleCxxInteractiveWindow DRIVER --display --expect last.png
  --stdout "rendered 3 frames"
  COMMAND $<TARGET_FILE:InteractiveWindow> --frames 3 --screenshot last.png)

# Python
hybridvr_add_example(NAME ExamplePythonMapperSwap PYTHON DRIVER --expect swap.png --stdout "rays [1-9]"
  COMMAND ${Python3_EXECUTABLE} ${_py}/mapper_swap.py --output=swap.png)
hybridvr_add_example(NAME ExamplePythonRenderVolume PYTHON
  DRIVER --volume ball.vti --expect ball.png --expect ball.jpg
  COMMAND sh -c "\"$0\" \"$1\" ball.vti ball.png && \"$0\" \"$1\" ball.vti ball.jpg --preset=ct-bone"
    ${Python3_EXECUTABLE} ${_py}/render_volume.py)
hybridvr_add_example(NAME ExamplePythonRenderVolume-brainsmall PYTHON
  DRIVER --require ${_brainsmall} --expect brainsmall.png
  COMMAND ${Python3_EXECUTABLE} ${_py}/render_volume.py ${_brainsmall} brainsmall.png)
hybridvr_add_example(NAME ExamplePythonBatchRender PYTHON
  DRIVER --volume a.vti --volume b.vti --expect out/a.png --expect out/b.png
    --expect out/orbit_002.exr --expect out/orbit.gif
  COMMAND ${Python3_EXECUTABLE} ${_py}/batch_render.py out a.vti b.vti --views=3)
hybridvr_add_example(NAME ExamplePythonFlyThrough PYTHON DRIVER --expect colon.gif --expect colon_first.png
  COMMAND ${Python3_EXECUTABLE} ${_py}/fly_through.py colon.gif --frames=6)
hybridvr_add_example(NAME ExamplePythonInteractiveWindow PYTHON DRIVER --display --expect last.png
  --stdout "rendered 3 frames"
  COMMAND ${Python3_EXECUTABLE} ${_py}/interactive_window.py --frames=3 --screenshot=last.png)

# cmake --install into a temporary prefix, then the program, the Python package and the C++
# examples (find_package(hybridvr)) used from there, outside the source and build trees.
add_test(NAME TestHybridVRInstall
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/Testing/test_install.py"
    "${CMAKE_BINARY_DIR}" "${CMAKE_BINARY_DIR}/Testing/Temporary/Install")
set_tests_properties(TestHybridVRInstall PROPERTIES
  SKIP_RETURN_CODE 125 TIMEOUT 600 LABELS "install;examples")
set(_install_env ${HYBRIDVR_SANITIZER_OPTIONS} ${_hybridvr_python_env}) # empty unless sanitized
if (_install_env)
  set_tests_properties(TestHybridVRInstall PROPERTIES ENVIRONMENT "${_install_env}")
endif ()

# The README's shell and Python code, as written.
if (HYBRIDVR_WRAP_PYTHON)
  add_test(NAME ExampleReadme
    COMMAND ${Python3_EXECUTABLE} "${CMAKE_CURRENT_SOURCE_DIR}/Testing/test_readme.py"
      "${HYBRIDVR_SOURCE_DIR}/README.md" "${CMAKE_BINARY_DIR}" "${_example_out}/ExampleReadme")
  set(_readme_env ${HYBRIDVR_SANITIZER_OPTIONS} "HYBRIDVR_DATA_DIR=${HYBRIDVR_DATA_DIR}"
    "PYTHONPATH=${HYBRIDVR_PYTHON_DIR}" ${_hybridvr_python_env})
  set_tests_properties(ExampleReadme PROPERTIES
    ENVIRONMENT "${_readme_env}"
    SKIP_RETURN_CODE 125 TIMEOUT 600 LABELS "examples")
endif ()
