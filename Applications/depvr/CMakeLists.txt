# The commands live in a library so that tests can call RunMain in-process.
add_library(depvrApp STATIC
  depvrCLI.cxx
  depvrScene.cxx
  depvrRenderCommand.cxx
  depvrRenderOptions.cxx
  depvrRenderChecks.cxx
  depvrRenderOptionParsing.cxx
  depvrRenderPipeline.cxx
  depvrRenderOutputs.cxx
  depvrRenderJson.cxx
  depvrPhantomCommand.cxx
  depvrInfoCommand.cxx
  depvrBench.cxx
  depvrPlot.cxx
  depvrRegisterCommand.cxx
  depvrSimulatePETCommand.cxx
  depvrBitmapFont.cxx
  depvrSlicePanel.cxx
  depvrSlicesCommand.cxx
  depvrFiguresCommand.cxx
  depvrColorMapMetricsCommand.cxx
  )
target_include_directories(depvrApp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# One version, the project's, for --version and every sidecar (they drifted apart when spelled out).
target_compile_definitions(depvrApp PUBLIC DEPVR_VERSION="${PROJECT_VERSION}")
target_link_libraries(depvrApp PUBLIC depvrRendering depvrFusion depvrIO depvrPhantom
  CLI11::CLI11 nlohmann_json::nlohmann_json)

target_link_libraries(depvrApp PUBLIC depvrRegistration depvrPreprocessing)

add_executable(depvr depvrMain.cxx)
target_link_libraries(depvr PRIVATE depvrApp)
if(TARGET depvrVTKComparison)
  target_link_libraries(depvrApp PUBLIC depvrVTKComparison)
endif()
