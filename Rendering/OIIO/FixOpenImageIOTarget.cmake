# Debian 12's OpenImageIOTargets.cmake lists /usr/include/opencv4 as an include directory of
# OpenImageIO::OpenImageIO although libopenimageio-dev needs no OpenCV header, and CMake
# refuses a missing include path. Keep only the include directories that exist. Include this
# after find_package(OpenImageIO) in every directory that links OpenImageIO::OpenImageIO.
if (TARGET OpenImageIO::OpenImageIO)
  get_target_property(_hybridvr_oiio_includes OpenImageIO::OpenImageIO
    INTERFACE_INCLUDE_DIRECTORIES)
  if (_hybridvr_oiio_includes)
    set(_hybridvr_oiio_existing)
    foreach (_hybridvr_oiio_dir IN LISTS _hybridvr_oiio_includes)
      if (EXISTS "${_hybridvr_oiio_dir}" OR _hybridvr_oiio_dir MATCHES "^\\$<")
        list(APPEND _hybridvr_oiio_existing "${_hybridvr_oiio_dir}")
      endif ()
    endforeach ()
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${_hybridvr_oiio_existing}")
  endif ()
endif ()
