add_subdirectory(depvr)
add_subdirectory(Cohort)
