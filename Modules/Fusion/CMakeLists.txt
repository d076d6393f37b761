depvr_add_library(Fusion SOURCES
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
target_link_libraries(depvrFusion PUBLIC depvrCore)
