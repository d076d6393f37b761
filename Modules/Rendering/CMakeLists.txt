depvr_add_library(Rendering SOURCES
  src/depvrDependentRenderingImageFilter.cxx
  src/depvrDependentRenderingPasses.cxx
  src/depvrSinglePassTraversal.cxx
  src/depvrTwoPassTraversal.cxx
  src/depvrBatchedTraversal.cxx
  src/depvrComparisonCompositing.cxx
  src/depvrEmptySpaceGrid.cxx
  src/depvrEmptySpaceGridMapping.cxx
  src/depvrEmptySpaceFootprint.cxx
  src/depvrRayKernel.cxx
  src/depvrGroundTruthRenderer.cxx
  src/depvrCursorOverlay.cxx
  src/depvrToleranceSettings.cxx
  )
target_link_libraries(depvrRendering PUBLIC depvrCore)
