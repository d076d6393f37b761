add_library(depvrRegistration STATIC
  src/depvrRigidRegistration.cxx
  src/depvrResampleVolume.cxx
  src/depvrTargetRegistrationError.cxx
  src/depvrForegroundMask.cxx
  )
target_include_directories(depvrRegistration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrRegistration PUBLIC depvrCore)
