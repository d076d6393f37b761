# depvr view (issue 24): the interactive viewer, on Qt 5 Widgets. The 3D view shows depvr's own
# pictures (the CPU renderer of Modules/Rendering), so it needs no OpenGL: a plain QWidget paints them.
set(CMAKE_AUTOMOC ON)
add_library(depvrViewerLib STATIC
  depvrViewerSession.cxx
  depvrRenderWorker.cxx
  depvrVolumeView.cxx
  depvrSliceView.cxx
  depvrViewerWindow.cxx
  depvrRampEditor.cxx
  depvrViewerBenchmark.cxx
  depvrViewerApp.cxx
  )
target_include_directories(depvrViewerLib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(depvrViewerLib PUBLIC depvrScene Qt5::Widgets)
add_executable(depvr-view depvrViewerMain.cxx)
target_link_libraries(depvr-view PRIVATE depvrViewerLib)

# Its tests: Testing/CMakeLists.txt (depvrViewerGTest, after GoogleTest is found).
