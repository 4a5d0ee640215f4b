# HybridVR::PluginVTK: the classes of the object-factory plugin. The loadable library that
# VTK_AUTOLOAD_PATH points at is made in Plugin/CMakeLists.txt.
vtk_module_add_module(HybridVR::PluginVTK
  CLASSES
    vtkHybridGPUVolumeRayCastMapper
    vtkHybridVolumeCompatibility
    vtkHybridVolumeObjectFactory)
