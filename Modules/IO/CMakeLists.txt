add_library(depvrIO STATIC src/depvrVolumeIO.cxx)
target_include_directories(depvrIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrIO PUBLIC depvrCore)
