# What `cmake --install` adds to the install rules of the modules (vtk_module_build installs
# the libraries, headers, hybridvr-targets.cmake and the module properties;
# vtk_module_wrap_python the Python modules; the top level the package's .py files):
#
#   <libdir>/cmake/hybridvr/hybridvr-config.cmake, -config-version.cmake   find_package(hybridvr)
#   <prefix>/lib/python3.X/dist-packages/hybridvr.pth   for prefixes other than /usr: Debian's
#                                                        python3 reads it (/usr/local) and finds
#                                                        the package in lib/python3/dist-packages
#   share/hybridvr/examples/{Cxx,Python,Scenes}         the examples, Cxx a CMake project of its own
#
# The build tree gets the same configuration files, so that another project may also use
# -Dhybridvr_DIR=<build>/lib/cmake/hybridvr.
include(CMakePackageConfigHelpers)

set(HYBRIDVR_CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/hybridvr")
set(HYBRIDVR_MODULES ${hybridvr_modules})
file(RELATIVE_PATH HYBRIDVR_CONFIG_TO_PREFIX "/prefix/${HYBRIDVR_CMAKE_DESTINATION}" "/prefix")
if (NOT HYBRIDVR_PYTHON_DESTINATION)
  set(HYBRIDVR_PYTHON_DESTINATION "")
endif ()
configure_file("${CMAKE_CURRENT_LIST_DIR}/hybridvr-config.cmake.in"
  "${CMAKE_BINARY_DIR}/${HYBRIDVR_CMAKE_DESTINATION}/hybridvr-config.cmake" @ONLY)
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${HYBRIDVR_CMAKE_DESTINATION}/hybridvr-config-version.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_BINARY_DIR}/${HYBRIDVR_CMAKE_DESTINATION}/hybridvr-config.cmake"
  "${CMAKE_BINARY_DIR}/${HYBRIDVR_CMAKE_DESTINATION}/hybridvr-config-version.cmake"
  DESTINATION "${HYBRIDVR_CMAKE_DESTINATION}")

if (HYBRIDVR_WRAP_PYTHON)
  # Debian's python3 looks in /usr/lib/python3/dist-packages (VTK's default destination, right
  # for --prefix /usr) and in /usr/local/lib/python3.X/dist-packages, not in
  # /usr/local/lib/python3/dist-packages: a .pth file there points at the package.
  set(_hybridvr_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
  install(CODE "
    if (NOT CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(_hybridvr_pth \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${_hybridvr_site}/hybridvr.pth\")
      message(STATUS \"Installing: \${_hybridvr_pth}\")
      file(WRITE \"\${_hybridvr_pth}\" \"\${CMAKE_INSTALL_PREFIX}/${HYBRIDVR_PYTHON_DESTINATION}\\n\")
    endif ()")
endif ()

install(DIRECTORY
  "${HYBRIDVR_SOURCE_DIR}/Examples/Cxx"
  "${HYBRIDVR_SOURCE_DIR}/Examples/Python"
  "${HYBRIDVR_SOURCE_DIR}/Examples/Scenes"
  DESTINATION "${CMAKE_INSTALL_DATADIR}/hybridvr/examples"
  PATTERN "__pycache__" EXCLUDE
  PATTERN "test_*.py" EXCLUDE)
