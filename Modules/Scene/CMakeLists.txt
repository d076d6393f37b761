# The description of a render shared by every front end (DESIGN.md 4): the option table, its
# validation, the scene files, and running it (read, preprocess, render, fuse, annotate, write).
depvr_add_library(Scene SOURCES
  src/depvrCommandLineParsing.cxx
  src/depvrRenderOptionTable.cxx
  src/depvrSceneFile.cxx
  src/depvrRenderValidation.cxx
  src/depvrRenderOptionParsing.cxx
  src/depvrRenderPipeline.cxx
  src/depvrRenderOutputs.cxx
  src/depvrRenderJson.cxx
  )
# One version, the project's, for --version and every sidecar (they drifted apart when spelled out).
target_compile_definitions(depvrScene PUBLIC DEPVR_VERSION="${PROJECT_VERSION}")
target_link_libraries(depvrScene PUBLIC depvrRendering depvrFusion depvrIO depvrPreprocessing depvrAnnotation
  CLI11::CLI11 nlohmann_json::nlohmann_json)
