# Issue 22: the API reference with Debian's doxygen (`make docs`: build/docs/html), and a test that
# the documented headers document every public class and member (no Doxygen warning).
find_program(DOXYGEN_EXECUTABLE doxygen)
if(DOXYGEN_EXECUTABLE)
  get_property(_headers GLOBAL PROPERTY DEPVR_INSTALLED_HEADERS)
  string(REPLACE ";" " " DOXYGEN_INPUT "${_headers}")
  # The module groups that the classes' \ingroup name.
  string(APPEND DOXYGEN_INPUT " ${PROJECT_SOURCE_DIR}/docs/api/depvrGroups.dox")
  set(DOXYGEN_OUTPUT ${PROJECT_BINARY_DIR}/docs)
  set(DOXYGEN_WARN_UNDOCUMENTED NO)
  configure_file(${PROJECT_SOURCE_DIR}/docs/api/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(docs COMMAND ${CMAKE_COMMAND} -E make_directory ${DOXYGEN_OUTPUT}
    COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/Doxyfile
    COMMENT "API reference in ${DOXYGEN_OUTPUT}/html" VERBATIM)
  # The strict check covers every exported module's public headers, documented member by member;
  # a new exported module is added here once its headers are.
  set(DEPVR_DOCUMENTED_MODULES VTKBridge Preprocessing Core IO Rendering Fusion Registration Annotation Scene)
  set(DOXYGEN_INPUT "${PROJECT_SOURCE_DIR}/docs/api/depvrGroups.dox")
  foreach(m IN LISTS DEPVR_DOCUMENTED_MODULES)
    string(APPEND DOXYGEN_INPUT " ${PROJECT_SOURCE_DIR}/Modules/${m}/include")
  endforeach()
  set(DOXYGEN_OUTPUT ${PROJECT_BINARY_DIR}/docs-check)
  set(DOXYGEN_WARN_UNDOCUMENTED YES)
  configure_file(${PROJECT_SOURCE_DIR}/docs/api/Doxyfile.in ${PROJECT_BINARY_DIR}/Doxyfile-check @ONLY)
  if(DEPVR_BUILD_TESTING)
    add_test(NAME depvr.docs.PublicHeadersAreDocumented
      COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${PROJECT_BINARY_DIR}/Doxyfile-check
              -DOUTPUT=${DOXYGEN_OUTPUT} -P ${PROJECT_SOURCE_DIR}/Testing/depvrDoxygenCheck.cmake)
  endif()
endif()
