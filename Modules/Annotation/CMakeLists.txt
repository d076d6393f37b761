# Pictures with text: the bitmap font, and the fused ortho-slice panel with its labels and colour bar.
depvr_add_library(Annotation SOURCES
  src/depvrBitmapFont.cxx
  src/depvrSlicePanel.cxx
  )
target_link_libraries(depvrAnnotation PUBLIC depvrFusion depvrPreprocessing depvrCore nlohmann_json::nlohmann_json)
