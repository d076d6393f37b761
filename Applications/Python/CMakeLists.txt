# Issue 23: the Python package depvr (docs/python.md): depvr/__init__.py over the native _depvr
# extension, built into ${CMAKE_BINARY_DIR}/python/depvr so that PYTHONPATH=build/python imports it,
# and installed into the interpreter's site-packages under the install prefix.
# NO_EXTRAS: no link-time optimisation (the module libraries are not compiled for it; it only
# made the link slower) and no stripping.
pybind11_add_module(_depvr MODULE NO_EXTRAS
  depvrPythonModule.cxx
  depvrPythonVolume.cxx
  )
target_link_libraries(_depvr PRIVATE depvrApp)
set(DEPVR_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/depvr)
set_target_properties(_depvr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DEPVR_PYTHON_PACKAGE_DIR})
# The Python half is copied at configure time (CMake reconfigures when it changes).
configure_file(depvr/__init__.py ${DEPVR_PYTHON_PACKAGE_DIR}/__init__.py COPYONLY)

# site-packages relative to the prefix, from the interpreter's own scheme; Debian's posix_local
# scheme puts "local/" before it because its prefix is /usr while installs go to /usr/local.
if(NOT DEFINED DEPVR_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; p = sysconfig.get_path('platlib', sysconfig.get_default_scheme(), vars={'platbase': '@P', 'base': '@P'}); p = p[3:]; print(p[6:] if p.startswith('local/') else p, end='')"
    OUTPUT_VARIABLE _depvr_site RESULT_VARIABLE _depvr_site_result)
  if(NOT _depvr_site_result EQUAL 0 OR _depvr_site STREQUAL "")
    set(_depvr_site "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(DEPVR_PYTHON_INSTALL_DIR ${_depvr_site} CACHE STRING "Python package directory, relative to the install prefix")
endif()
# The installed extension finds the installed module libraries (shared since 0.2) from where it lies.
file(RELATIVE_PATH _depvr_py_to_lib /P/${DEPVR_PYTHON_INSTALL_DIR}/depvr /P/${CMAKE_INSTALL_LIBDIR})
set_target_properties(_depvr PROPERTIES INSTALL_RPATH "$ORIGIN/${_depvr_py_to_lib}")
install(TARGETS _depvr LIBRARY DESTINATION ${DEPVR_PYTHON_INSTALL_DIR}/depvr COMPONENT python)
install(FILES depvr/__init__.py DESTINATION ${DEPVR_PYTHON_INSTALL_DIR}/depvr COMPONENT python)

# Its test (PythonBindings) is declared in Testing/CMakeLists.txt, where testing is enabled.
