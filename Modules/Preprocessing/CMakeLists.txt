add_library(depvrPreprocessing STATIC
  src/depvrWindowLevelImageFilter.cxx
  src/depvrGradientWeightingImageFilter.cxx
  )
target_include_directories(depvrPreprocessing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrPreprocessing PUBLIC depvrCore)
