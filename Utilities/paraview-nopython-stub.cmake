# Configuring against Debian 12's ParaView 5.11 (paraview-dev) without python3-paraview, which
# conflicts with python3-vtk9 (both ship `vtkmodules`). The package configurations of
# ParaView's VTK and of ParaView itself load target files whose files come with
# python3-paraview (Python modules, pvpython): CMake refuses an imported target whose file is
# missing, and a target file returns early only when all its targets exist already. This file,
# passed as -DCMAKE_PROJECT_INCLUDE_BEFORE=Utilities/paraview-nopython-stub.cmake together with
# -DVTK_DIR=<paraview>/vtk (and -DParaView_DIR=<paraview> for ParaView itself, as the ParaView
# plugin's configuration does), defines those targets first: libraries as empty imported
# interfaces, executables at the package's path when the file is there. Python wrapping must
# be off (-DHYBRIDVR_WRAP_PYTHON=OFF for the main tree). Nothing on the system changes.
set(_hybridvr_stub_files)
if (VTK_DIR)
  list(APPEND _hybridvr_stub_files "${VTK_DIR}/VTKPython-targets.cmake")
endif ()
if (ParaView_DIR)
  list(APPEND _hybridvr_stub_files
    "${ParaView_DIR}/ParaViewPython-targets.cmake" "${ParaView_DIR}/ParaViewTools-targets.cmake")
endif ()
foreach (_hybridvr_file IN LISTS _hybridvr_stub_files)
  if (NOT EXISTS "${_hybridvr_file}")
    continue ()
  endif ()
  # The package's prefix: what comes before /lib/ (Debian: /usr).
  string(REGEX REPLACE "/lib/.*" "" _hybridvr_prefix "${_hybridvr_file}")
  file(STRINGS "${_hybridvr_file}" _hybridvr_lines
    REGEX "^add_(library|executable)\\((VTK|ParaView)::[A-Za-z0-9_]+ ")
  foreach (_hybridvr_line IN LISTS _hybridvr_lines)
    string(REGEX REPLACE "^add_([a-z]+)\\(([A-Za-z]+::([A-Za-z0-9_]+)) .*" "\\1;\\2;\\3"
      _hybridvr_parts "${_hybridvr_line}")
    list(GET _hybridvr_parts 0 _hybridvr_kind)
    list(GET _hybridvr_parts 1 _hybridvr_target)
    list(GET _hybridvr_parts 2 _hybridvr_name)
    if (TARGET ${_hybridvr_target})
      continue ()
    endif ()
    if (_hybridvr_kind STREQUAL "library")
      add_library(${_hybridvr_target} INTERFACE IMPORTED)
    else ()
      add_executable(${_hybridvr_target} IMPORTED)
      if (EXISTS "${_hybridvr_prefix}/bin/${_hybridvr_name}")
        set_target_properties(${_hybridvr_target} PROPERTIES
          IMPORTED_LOCATION "${_hybridvr_prefix}/bin/${_hybridvr_name}")
      endif ()
    endif ()
  endforeach ()
endforeach ()
unset(_hybridvr_stub_files)
unset(_hybridvr_file)
unset(_hybridvr_lines)
unset(_hybridvr_parts)
unset(_hybridvr_prefix)
