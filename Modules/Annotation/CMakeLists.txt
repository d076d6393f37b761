# Pictures with text: the bitmap font, and the fused ortho-slice panel with its labels and colour bar.
add_library(depvrAnnotation STATIC
  src/depvrBitmapFont.cxx
  src/depvrSlicePanel.cxx
  )
target_include_directories(depvrAnnotation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(depvrAnnotation PUBLIC depvrFusion depvrPreprocessing depvrCore nlohmann_json::nlohmann_json)
