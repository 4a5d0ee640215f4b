# Debian 12 ships the wrapping hierarchy files of ParaView's VTK and ParaView modules
# (lib/<arch>/vtk/hierarchy/ParaView/*-hierarchy.txt) in python3-paraview, not in paraview-dev,
# while the imported targets of paraview-dev point at them. The client-server wrapping of the
# plugin's modules reads them. With HYBRIDVR_PARAVIEW_PYTHON_ROOT set to a folder where
# python3-paraview is unpacked (dpkg -x, not installed), each missing file is taken from there.
set(HYBRIDVR_PARAVIEW_PYTHON_ROOT "" CACHE PATH
  "Folder where python3-paraview is unpacked (dpkg -x): its wrapping hierarchy files are used")

get_property(_hybridvr_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
set(_hybridvr_missing 0)
foreach (_hybridvr_target IN LISTS _hybridvr_imported)
  if (NOT _hybridvr_target MATCHES "^(VTK|ParaView)::")
    continue ()
  endif ()
  get_property(_hybridvr_type TARGET "${_hybridvr_target}" PROPERTY TYPE)
  if (_hybridvr_type STREQUAL "EXECUTABLE")
    continue ()
  endif ()
  get_property(_hybridvr_file TARGET "${_hybridvr_target}" PROPERTY INTERFACE_vtk_module_hierarchy)
  if (NOT _hybridvr_file OR EXISTS "${_hybridvr_file}")
    continue ()
  endif ()
  if (HYBRIDVR_PARAVIEW_PYTHON_ROOT AND EXISTS "${HYBRIDVR_PARAVIEW_PYTHON_ROOT}${_hybridvr_file}")
    set_property(TARGET "${_hybridvr_target}" PROPERTY
      INTERFACE_vtk_module_hierarchy "${HYBRIDVR_PARAVIEW_PYTHON_ROOT}${_hybridvr_file}")
  else ()
    math(EXPR _hybridvr_missing "${_hybridvr_missing} + 1")
  endif ()
endforeach ()
if (_hybridvr_missing)
  message(WARNING "hybridvr ParaView plugin: ${_hybridvr_missing} wrapping hierarchy files of "
    "ParaView's modules are missing (Debian ships them in python3-paraview): set "
    "HYBRIDVR_PARAVIEW_PYTHON_ROOT to a folder where it is unpacked (dpkg -x); "
    "modules that depend on them will not wrap.")
endif ()
unset(_hybridvr_imported)
unset(_hybridvr_missing)
