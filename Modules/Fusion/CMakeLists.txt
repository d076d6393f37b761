add_library(depvrFusion STATIC
  src/depvrFusionImageFilter.cxx
  src/depvrHSVFusionImageFilter.cxx
  src/depvrWeightedFusionImageFilter.cxx
  src/depvrPictures.cxx
  src/depvrOrthoSlice.cxx
  src/depvrColorScience.cxx
  src/depvrPerceptualColorMap.cxx
  src/depvrPerceptualFusionImageFilter.cxx
  src/depvrFusionColorMap.cxx
  src/depvrColorMapMetrics.cxx
  )
target_include_directories(depvrFusion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrFusion PUBLIC depvrCore)
