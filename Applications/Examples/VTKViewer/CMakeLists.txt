# Example 2 (docs/library.md): the bridge's picture in an interactive VTK window.
cmake_minimum_required(VERSION 3.16)
project(depvrVTKViewerExample LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(depvr 0.2 REQUIRED COMPONENTS VTKBridge)
find_package(VTK 9 REQUIRED COMPONENTS RenderingCore RenderingOpenGL2 InteractionStyle)
add_executable(depvrVTKViewer depvrVTKViewer.cxx)
target_link_libraries(depvrVTKViewer PRIVATE depvr::VTKBridge depvr::IO VTK::RenderingCore VTK::RenderingOpenGL2
  VTK::InteractionStyle)
vtk_module_autoinit(TARGETS depvrVTKViewer MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)
