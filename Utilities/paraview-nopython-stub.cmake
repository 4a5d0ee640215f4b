# Building against ParaView 5.11's VTK 9.2 (Debian paraview-dev) without python3-paraview,
# which conflicts with python3-vtk9: ParaView's vtk-config.cmake always loads
# VTKPython-targets.cmake, which fails when the Python modules are not installed. This file,
# passed as -DCMAKE_PROJECT_INCLUDE_BEFORE=Utilities/paraview-nopython-stub.cmake together with
# -DVTK_DIR=<paraview>/vtk -DHYBRIDVR_WRAP_PYTHON=OFF, defines those Python targets as empty
# imported interfaces first, so the targets file returns early. Nothing on the system changes.
if (NOT VTK_DIR OR NOT EXISTS "${VTK_DIR}/VTKPython-targets.cmake")
  return ()
endif ()
file(STRINGS "${VTK_DIR}/VTKPython-targets.cmake" _hybridvr_py_targets
  REGEX "^add_library\\(VTK::[A-Za-z0-9_]+ ")
foreach (_line IN LISTS _hybridvr_py_targets)
  string(REGEX REPLACE "^add_library\\((VTK::[A-Za-z0-9_]+) .*" "\\1" _t "${_line}")
  if (NOT TARGET ${_t})
    add_library(${_t} INTERFACE IMPORTED)
  endif ()
endforeach ()
