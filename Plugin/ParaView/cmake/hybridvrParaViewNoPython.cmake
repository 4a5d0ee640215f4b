# Configuring against Debian 12's ParaView 5.11 (paraview-dev) without python3-paraview, which
# conflicts with python3-vtk9 (both ship `vtkmodules`). ParaView's package configuration loads
# target files whose files come with python3-paraview (its Python modules and pvpython); CMake
# refuses an imported target whose file is missing, and a target file returns early only when
# all its targets exist already. Passed as CMAKE_PROJECT_INCLUDE_BEFORE with ParaView_DIR and
# VTK_DIR set, this file defines those targets first: libraries as empty interfaces,
# executables at the path the package gives when the file is there. The plugin needs none of
# them (paraview_add_plugin wraps for Python only what PYTHON_MODULES names). Nothing on the
# system changes.
include("${CMAKE_CURRENT_LIST_DIR}/../../../Utilities/paraview-nopython-stub.cmake")

if (NOT ParaView_DIR)
  return ()
endif ()
foreach (_hybridvr_file IN ITEMS ParaViewPython-targets.cmake ParaViewTools-targets.cmake)
  set(_hybridvr_path "${ParaView_DIR}/${_hybridvr_file}")
  if (NOT EXISTS "${_hybridvr_path}")
    continue ()
  endif ()
  file(STRINGS "${_hybridvr_path}" _hybridvr_lines
    REGEX "^add_(library|executable)\\(ParaView::[A-Za-z0-9_]+ ")
  foreach (_hybridvr_line IN LISTS _hybridvr_lines)
    string(REGEX REPLACE "^add_([a-z]+)\\(ParaView::([A-Za-z0-9_]+) .*" "\\1;\\2" _hybridvr_kind "${_hybridvr_line}")
    list(GET _hybridvr_kind 0 _hybridvr_type)
    list(GET _hybridvr_kind 1 _hybridvr_name)
    if (TARGET ParaView::${_hybridvr_name})
      continue ()
    endif ()
    if (_hybridvr_type STREQUAL "library")
      add_library(ParaView::${_hybridvr_name} INTERFACE IMPORTED)
    else ()
      add_executable(ParaView::${_hybridvr_name} IMPORTED)
      # The package's prefix is three levels above its CMake folder (lib/<arch>/cmake/paraview-5.11).
      get_filename_component(_hybridvr_prefix "${ParaView_DIR}/../../../.." ABSOLUTE)
      if (EXISTS "${_hybridvr_prefix}/bin/${_hybridvr_name}")
        set_target_properties(ParaView::${_hybridvr_name} PROPERTIES
          IMPORTED_LOCATION "${_hybridvr_prefix}/bin/${_hybridvr_name}")
      endif ()
    endif ()
  endforeach ()
endforeach ()
unset(_hybridvr_file)
unset(_hybridvr_path)
unset(_hybridvr_lines)
