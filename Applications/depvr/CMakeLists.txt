# The commands live in a library so that tests can call RunMain in-process.
add_library(depvrApp STATIC
  depvrCLI.cxx
  depvrRenderCommand.cxx
  depvrPhantomCommand.cxx
  depvrInfoCommand.cxx
  depvrBench.cxx
  depvrBenchAccuracy.cxx
  depvrPlot.cxx
  depvrRegisterCommand.cxx
  depvrSimulatePETCommand.cxx
  depvrSlicesCommand.cxx
  depvrFiguresCommand.cxx
  depvrColorMapMetricsCommand.cxx
  depvrCohortCommand.cxx
  depvrViewCommand.cxx
  )
target_include_directories(depvrApp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(depvrApp PUBLIC depvrScene depvrRendering depvrFusion depvrIO depvrPhantom
  CLI11::CLI11 nlohmann_json::nlohmann_json)

target_link_libraries(depvrApp PUBLIC depvrRegistration depvrPreprocessing)

add_executable(depvr depvrMain.cxx)
target_link_libraries(depvr PRIVATE depvrApp)
if(TARGET depvrVTKComparison)
  target_link_libraries(depvrApp PUBLIC depvrVTKComparison)
endif()

# Issue 25: 'depvr cohort' finds the Snakemake workflow in the source tree when it is not installed.
target_compile_definitions(depvrApp PRIVATE DEPVR_COHORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}/Applications/Cohort")
