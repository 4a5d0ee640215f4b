# Tests of the ParaView plugin, run from the main build: pvbatch with the plugin, serial and
# under mpiexec. They read the images with hybridvr's Python comparison helpers (python3-vtk9),
# and run pvbatch with ParaView's own Python modules (python3-paraview, unpacked privately).
set(_pv_tests
  ParaViewHybridRayCast test_paraview_plugin.py
  ParaViewHybridRayCastDistributed test_paraview_distributed.py)
if (NOT HYBRIDVR_PARAVIEW_PLUGIN_BUILT)
  # Reported as skipped, with the reason, where the plugin could not be built.
  foreach (_name IN ITEMS ParaViewHybridRayCast ParaViewHybridRayCastDistributed)
    add_test(NAME ${_name}
      COMMAND "${CMAKE_COMMAND}" -E echo "SKIP: the ParaView plugin was not built: ${_hybridvr_pv_missing}")
    set_tests_properties(${_name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:" LABELS "python;plugin;paraview")
  endforeach ()
  return ()
endif ()
while (_pv_tests)
  list(POP_FRONT _pv_tests _name _file)
  hybridvr_add_python_test(NAME ${_name} FILE "${CMAKE_CURRENT_SOURCE_DIR}/${_file}"
    LABELS plugin paraview TIMEOUT 600)
  if (TEST ${_name})
    set_property(TEST ${_name} APPEND PROPERTY ENVIRONMENT
      "HYBRIDVR_PARAVIEW_BUILD_DIR=${HYBRIDVR_PARAVIEW_BUILD_DIR}"
      "HYBRIDVR_PARAVIEW_PYTHONPATH=${HYBRIDVR_PARAVIEW_PYTHON_ROOT}/usr/lib/python3/dist-packages"
      "HYBRIDVR_PVBATCH=${HYBRIDVR_PVBATCH}"
      "HYBRIDVR_MPIEXEC=${HYBRIDVR_MPIEXEC}"
      "PYTEST_ADDOPTS=-s") # the measured numbers in the log, passed or not
    # pytest exits 0 when it skips; ctest must say "skipped".
    set_property(TEST ${_name} PROPERTY SKIP_REGULAR_EXPRESSION "SKIPPED \\[")
  endif ()
endwhile ()
