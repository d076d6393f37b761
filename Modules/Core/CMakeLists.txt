depvr_add_library(Core SOURCES
  src/depvrCamera.cxx
  src/depvrPiecewiseLinearTransferFunction.cxx
  src/depvrSigmoidTransferFunction.cxx
  src/depvrMaterialTransferFunction.cxx
  src/depvrVolumeStatistics.cxx
  src/depvrBackgroundEstimate.cxx
  src/depvrITKErrorText.cxx
  )
target_link_libraries(depvrCore PUBLIC ${ITK_LIBRARIES})
