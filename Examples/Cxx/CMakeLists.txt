# hybridvr's C++ examples: a CMake project of its own that finds an installed hybridvr.
#
#   cmake -S <prefix>/share/hybridvr/examples/Cxx -B build -G Ninja \
#         -DCMAKE_PREFIX_PATH=<prefix>        (not needed for /usr or /usr/local)
#   cmake --build build
#   build/MapperSwap my_volume.nii.gz my_volume.png
#
# Inside hybridvr's own build it is built against the build tree's targets (and each example
# runs as a test: ../CMakeLists.txt).
cmake_minimum_required(VERSION 3.16)
project(hybridvrExamples LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if (NOT TARGET HybridVR::RenderingHybridVolume) # not inside hybridvr's own build
  # The VTK modules the examples use directly, then hybridvr (with the same VTK).
  find_package(VTK REQUIRED COMPONENTS
    CommonCore CommonDataModel IOImage IOXML ImagingCore InteractionStyle
    RenderingCore RenderingOpenGL2 RenderingUI RenderingVolume RenderingVolumeOpenGL2)
  find_package(hybridvr 0.1 REQUIRED)
endif ()

# A minimal pipeline: vtkGPUVolumeRayCastMapper swapped for vtkHybridVolumeRayCastMapper.
add_executable(MapperSwap MapperSwap.cxx)
target_link_libraries(MapperSwap PRIVATE
  HybridVR::RenderingHybridVolume HybridVR::RenderingHeadless HybridVR::IOOIIO
  VTK::IOImage VTK::IOXML VTK::ImagingCore VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# A headless batch: volumes of any format, a preset, several views, images with statistics.
add_executable(BatchRender BatchRender.cxx)
target_link_libraries(BatchRender PRIVATE
  HybridVR::RenderingHybridVolume HybridVR::RenderingScene HybridVR::RenderingTools
  HybridVR::RenderingHeadless HybridVR::IOOIIO
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# A fly-through inside a volume (virtual colonoscopy), as an animation.
add_executable(FlyThrough FlyThrough.cxx)
target_link_libraries(FlyThrough PRIVATE
  HybridVR::RenderingHybridVolume HybridVR::RenderingScene HybridVR::RenderingTools
  HybridVR::RenderingHeadless HybridVR::IOOIIO
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# An interactive window on the screen (X display).
add_executable(InteractiveWindow InteractiveWindow.cxx)
target_link_libraries(InteractiveWindow PRIVATE
  HybridVR::RenderingHybridVolume HybridVR::RenderingScene HybridVR::RenderingTools
  HybridVR::RenderingHeadless HybridVR::IOOIIO
  VTK::ImagingCore VTK::InteractionStyle VTK::RenderingOpenGL2 VTK::RenderingUI
  VTK::RenderingVolumeOpenGL2)
