add_library(depvrCore STATIC
  src/depvrCamera.cxx
  src/depvrPiecewiseLinearTransferFunction.cxx
  src/depvrSigmoidTransferFunction.cxx
  src/depvrMaterialTransferFunction.cxx
  src/depvrVolumeStatistics.cxx
  src/depvrBackgroundEstimate.cxx
  )
target_include_directories(depvrCore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrCore PUBLIC ${ITK_LIBRARIES})
