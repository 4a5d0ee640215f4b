# HybridVR::RenderingHeadless: OpenGL render windows that need no X server, and the class that
# chooses a window backend (auto, egl, egl-device, egl-surfaceless, glx, osmesa).

set(classes
  vtkHybridEGLRenderWindow
  vtkHybridRenderWindowFactory)

vtk_module_add_module(HybridVR::RenderingHeadless
  CLASSES ${classes})

# EGL: the window talks to libEGL directly (glvnd's libEGL on Debian). Extension entry points are
# loaded at run time with eglGetProcAddress.
find_package(OpenGL QUIET COMPONENTS EGL)
if (TARGET OpenGL::EGL)
  vtk_module_link(HybridVR::RenderingHeadless PRIVATE OpenGL::EGL)
else ()
  find_path(HYBRIDVR_EGL_INCLUDE_DIR NAMES EGL/egl.h)
  find_library(HYBRIDVR_EGL_LIBRARY NAMES EGL)
  if (NOT HYBRIDVR_EGL_INCLUDE_DIR OR NOT HYBRIDVR_EGL_LIBRARY)
    message(FATAL_ERROR "hybridvr: libEGL and EGL/egl.h are needed (Debian: libegl-dev)")
  endif ()
  vtk_module_include(HybridVR::RenderingHeadless PRIVATE "${HYBRIDVR_EGL_INCLUDE_DIR}")
  vtk_module_link(HybridVR::RenderingHeadless PRIVATE "${HYBRIDVR_EGL_LIBRARY}")
endif ()

# X11: only to ask whether an X display answers before a GLX window is tried (VTK's X window
# aborts the process when it cannot open the display).
find_package(X11 QUIET)
if (TARGET X11::X11)
  vtk_module_link(HybridVR::RenderingHeadless PRIVATE X11::X11)
  vtk_module_definitions(HybridVR::RenderingHeadless PRIVATE HYBRIDVR_HAVE_X11=1)
endif ()
