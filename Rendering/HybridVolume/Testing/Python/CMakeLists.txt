# Python tests of HybridVR::RenderingHybridVolume (the wrapped mapper, hybridvr.frame_statistics).
hybridvr_add_python_test(NAME PythonHybridVolumeRayCastMapper
  FILE "${CMAKE_CURRENT_SOURCE_DIR}/test_hybrid_mapper.py" LABELS mapper)
