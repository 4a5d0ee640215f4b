# The hybridvr command-line program (usage: ../README.md): build/bin/hybridvr.
# It runs without extra environment: the top level sets the build RPATH.
find_package(nlohmann_json 3 REQUIRED)

add_executable(hybridvr hybridvr.cxx)
target_link_libraries(hybridvr
  PRIVATE
    HybridVR::RenderingScene
    HybridVR::RenderingHeadless
    HybridVR::RenderingHybridVolume
    HybridVR::RenderingReference
    VTK::CommonCore
    VTK::CommonDataModel
    VTK::CommonMath
    VTK::RenderingCore
    VTK::RenderingOpenGL2
    VTK::RenderingVolume
    VTK::RenderingVolumeOpenGL2
    nlohmann_json::nlohmann_json)
target_compile_definitions(hybridvr PRIVATE "HYBRIDVR_VERSION=\"${PROJECT_VERSION}\"")

# Image output, where this build has HybridVR::IOOIIO; without it the program says so.
if (TARGET HybridVR::IOOIIO)
  target_link_libraries(hybridvr PRIVATE HybridVR::IOOIIO)
  target_compile_definitions(hybridvr PRIVATE HYBRIDVR_HAVE_OIIO=1)
else ()
  message(STATUS "hybridvr CLI: HybridVR::IOOIIO is not built; the CLI writes no images")
endif ()

# Object-factory overrides (vtkGPUVolumeRayCastMapper -> its OpenGL implementation, ...).
vtk_module_autoinit(TARGETS hybridvr
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 HybridVR::RenderingScene
    HybridVR::RenderingHeadless HybridVR::RenderingHybridVolume HybridVR::RenderingReference)

install(TARGETS hybridvr RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
