cmake_minimum_required(VERSION 3.16)
# C is enabled because ITK's HDF5 and VTK's MPI targets need it.
project(depvr VERSION 0.1.10 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(DEPVR_BUILD_TESTING "Build the GoogleTest suites" ON)

# Only the ITK components depvr uses: each one costs configure and link time.
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon
  ITKIOImageBase
  ITKIONIFTI
  ITKIONRRD
  ITKIOMeta
  ITKIOPNG
  ITKTransform
  ITKIOTransformBase
  ITKIOTransformInsightLegacy
  ITKImageGrid
  ITKIOGDCM
  ITKGDCM
  ITKRegistrationMethodsv4
  ITKOptimizersv4
  ITKMetricsv4
  ITKSmoothing
  ITKImageGradient
  ITKImageIntensity
  ITKImageFunction
  ITKImageStatistics
  ITKStatistics
  ITKTransformFactory
  )
include(${ITK_USE_FILE})
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Contraction of a*b+c into FMA could differ between two inlined copies of the same sample
# code; the single- and two-pass renderers must agree bit for bit, so it is off everywhere.
add_compile_options(-Wall -Wextra -ffp-contract=off)

# depvr view (issue 24): the Qt 5 viewer, built when Qt 5 Widgets is found (off in build-sanitize).
find_package(Qt5 5.11 QUIET COMPONENTS Widgets Test)
if(Qt5Widgets_FOUND)
  set(DEPVR_BUILD_VIEWER_DEFAULT ON)
else()
  set(DEPVR_BUILD_VIEWER_DEFAULT OFF)
endif()
option(DEPVR_BUILD_VIEWER "Build depvr-view, the interactive Qt 5 viewer (depvr view)" ${DEPVR_BUILD_VIEWER_DEFAULT})
if(DEPVR_BUILD_VIEWER)
  find_package(Qt5 5.11 REQUIRED COMPONENTS Widgets Test)
endif()

add_subdirectory(Modules)
add_subdirectory(Applications)
if(DEPVR_BUILD_TESTING)
  enable_testing()
  include(GoogleTest)
  find_package(GTest REQUIRED)
  add_subdirectory(Testing)
endif()
