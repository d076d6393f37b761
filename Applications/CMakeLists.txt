add_subdirectory(depvr)
