depvr_add_library(Preprocessing SOURCES
  src/depvrWindowLevelImageFilter.cxx
  src/depvrGradientWeightingImageFilter.cxx
  )
target_link_libraries(depvrPreprocessing PUBLIC depvrCore)
