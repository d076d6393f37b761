depvr_add_library(Registration SOURCES
  src/depvrRigidRegistration.cxx
  src/depvrResampleVolume.cxx
  src/depvrTargetRegistrationError.cxx
  src/depvrForegroundMask.cxx
  src/depvrOutlierMask.cxx
  )
target_link_libraries(depvrRegistration PUBLIC depvrCore)
