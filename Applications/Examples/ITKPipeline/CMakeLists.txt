# Example 1 (docs/library.md): an ITK program on an installed depvr: read, register, render, fuse.
cmake_minimum_required(VERSION 3.16)
project(depvrITKPipelineExample LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(depvr 0.2 REQUIRED)
add_executable(depvrITKPipeline depvrITKPipeline.cxx)
target_link_libraries(depvrITKPipeline PRIVATE depvr::Scene depvr::Registration)
