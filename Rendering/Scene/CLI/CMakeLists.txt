# The hybridvr command-line program (DESIGN.md section 4): build/bin/hybridvr.
# It runs without extra environment: the top level sets the build RPATH.
find_package(nlohmann_json 3 REQUIRED)

add_executable(hybridvr hybridvr.cxx)
target_link_libraries(hybridvr
  PRIVATE
    HybridVR::RenderingScene
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::CommonMath
    VTK::RenderingCore
    VTK::RenderingOpenGL2
    VTK::RenderingVolume
    VTK::RenderingVolumeOpenGL2
    nlohmann_json::nlohmann_json)
target_compile_definitions(hybridvr PRIVATE "HYBRIDVR_VERSION=\"${PROJECT_VERSION}\"")

# The other modules of the project, where this build has them. Each one left out removes a
# feature with a clear message: no headless window (only VTK's X window), no image output,
# no `--mapper reference`, no `--mapper hybrid` (the default mapper becomes vtk-gpu).
set(_hybridvr_cli_modules VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
foreach (_pair IN ITEMS
    "HybridVR::RenderingHeadless|HYBRIDVR_HAVE_HEADLESS"
    "HybridVR::IOOIIO|HYBRIDVR_HAVE_OIIO"
    "HybridVR::RenderingReference|HYBRIDVR_HAVE_REFERENCE"
    "HybridVR::RenderingHybridVolume|HYBRIDVR_HAVE_HYBRID_MAPPER")
  string(REPLACE "|" ";" _pair "${_pair}")
  list(GET _pair 0 _module)
  list(GET _pair 1 _macro)
  if (TARGET ${_module})
    target_link_libraries(hybridvr PRIVATE ${_module})
    target_compile_definitions(hybridvr PRIVATE ${_macro}=1)
    list(APPEND _hybridvr_cli_modules ${_module})
  else ()
    message(STATUS "hybridvr CLI: ${_module} is not built; the CLI goes without it")
  endif ()
endforeach ()

# Object-factory overrides (vtkGPUVolumeRayCastMapper -> its OpenGL implementation, ...).
vtk_module_autoinit(TARGETS hybridvr MODULES ${_hybridvr_cli_modules})

install(TARGETS hybridvr RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
