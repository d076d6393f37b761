# depvr_add_library(<Module> SOURCES ... [INTERNAL]): the library depvr<Module> of one module.
#
# An exported module (the default) is shared when DEPVR_SHARED_LIBS is on (VERSION and SOVERSION
# from the project: an ABI per minor version while depvr is 0.x), is installed with its public
# headers (the module's include/*.h) under include/depvr-<major.minor>/, and is exported as
# depvr::<Module>. An INTERNAL module (the phantom, the VTK yardstick) is static, used by the
# executable and the tests only, and not installed.
include(GNUInstallDirs)
set(DEPVR_INSTALL_INCLUDE_DIR "${CMAKE_INSTALL_INCLUDEDIR}/depvr-${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
set(DEPVR_INSTALL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/depvr-${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
set_property(GLOBAL PROPERTY DEPVR_EXPORTED_MODULES "")
set_property(GLOBAL PROPERTY DEPVR_INSTALLED_HEADERS "")

function(depvr_add_library module)
  cmake_parse_arguments(L "INTERNAL" "" "SOURCES" ${ARGN})
  set(target depvr${module})
  if(L_INTERNAL)
    add_library(${target} STATIC ${L_SOURCES})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    return()
  endif()
  if(DEPVR_SHARED_LIBS)
    add_library(${target} SHARED ${L_SOURCES})
    # Every symbol resolved when the library is linked: a dependency missing from the target's
    # link line (the VTK bridge once lacked VTK::IOImage) fails here, not in an application.
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  else()
    add_library(${target} STATIC ${L_SOURCES})
  endif()
  add_library(depvr::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${DEPVR_INSTALL_INCLUDE_DIR}>)
  # The libraries find each other beside themselves once installed.
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    EXPORT_NAME ${module}
    INSTALL_RPATH "$ORIGIN")
  install(TARGETS ${target} EXPORT depvrTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime NAMELINK_COMPONENT Development
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hxx)
  install(FILES ${headers} DESTINATION ${DEPVR_INSTALL_INCLUDE_DIR} COMPONENT Development)
  set_property(GLOBAL APPEND PROPERTY DEPVR_EXPORTED_MODULES ${module})
  set_property(GLOBAL APPEND PROPERTY DEPVR_INSTALLED_HEADERS ${headers})
endfunction()
