depvr_add_library(Phantom INTERNAL SOURCES src/depvrPotsPhantom.cxx)
target_link_libraries(depvrPhantom PUBLIC depvrCore)
target_sources(depvrPhantom PRIVATE src/depvrSimulatedPET.cxx)
