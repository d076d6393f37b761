add_subdirectory(depvr)
if(DEPVR_BUILD_VIEWER)
  add_subdirectory(Viewer)
endif()
