add_library(depvrPhantom STATIC src/depvrPotsPhantom.cxx)
target_include_directories(depvrPhantom PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrPhantom PUBLIC depvrCore)
target_sources(depvrPhantom PRIVATE src/depvrSimulatedPET.cxx)
