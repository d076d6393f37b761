# Example 3 (docs/library.md): depvr's filters as stages of a larger ITK pipeline.
cmake_minimum_required(VERSION 3.16)
project(depvrPreprocessingPipelineExample LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(depvr 0.2 REQUIRED)
add_executable(depvrPreprocessingPipeline depvrPreprocessingPipeline.cxx)
target_link_libraries(depvrPreprocessingPipeline PRIVATE depvr::Scene depvr::Preprocessing)
