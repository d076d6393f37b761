# The installed package (issue 22): the executable, the exported modules' libraries and public
# headers (CMake/depvrLibrary.cmake), and a CMake package in lib/cmake/depvr-<major.minor>/ with
# the targets depvr::<Module> and depvr::depvr (every module).
include(CMakePackageConfigHelpers)

get_property(DEPVR_EXPORTED_MODULES GLOBAL PROPERTY DEPVR_EXPORTED_MODULES)
add_library(depvrAll INTERFACE)
foreach(module IN LISTS DEPVR_EXPORTED_MODULES)
  target_link_libraries(depvrAll INTERFACE depvr${module})
endforeach()
set_target_properties(depvrAll PROPERTIES EXPORT_NAME depvr)
add_library(depvr::depvr ALIAS depvrAll)
install(TARGETS depvrAll EXPORT depvrTargets)

# The executable finds the libraries in ../lib once installed (the build tree's RPATH is CMake's).
file(RELATIVE_PATH _depvr_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(depvr PROPERTIES INSTALL_RPATH "$ORIGIN/${_depvr_bin_to_lib}")
install(TARGETS depvr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)

install(EXPORT depvrTargets NAMESPACE depvr:: DESTINATION ${DEPVR_INSTALL_CMAKE_DIR} COMPONENT Development)
if(TARGET depvrVTKBridge)
  set(DEPVR_HAS_VTK_BRIDGE ON)
else()
  set(DEPVR_HAS_VTK_BRIDGE OFF)
endif()
configure_package_config_file(CMake/depvrConfig.cmake.in ${PROJECT_BINARY_DIR}/depvrConfig.cmake
  INSTALL_DESTINATION ${DEPVR_INSTALL_CMAKE_DIR})
# 0.x: a minor version is an ABI and an API (SOVERSION major.minor); 0.2 accepts requests for 0.2
# only. From 1.0 on, SameMajorVersion would be the rule.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/depvrConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/depvrConfig.cmake ${PROJECT_BINARY_DIR}/depvrConfigVersion.cmake
  DESTINATION ${DEPVR_INSTALL_CMAKE_DIR} COMPONENT Development)
