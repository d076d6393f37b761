cmake_minimum_required(VERSION 3.16)
# C is enabled because ITK's HDF5 and VTK's MPI targets need it.
project(depvr VERSION 0.2.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Issue 23: the Python extension links the module libraries (static today) into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(DEPVR_BUILD_TESTING "Build the GoogleTest suites" ON)
# Issue 22: the modules are shared libraries that other applications link (an installed package,
# CMake/depvrInstall.cmake); the sanitizer build keeps them static (instrumented shared libraries
# would need the sanitizer runtimes and the fuzzers' coverage symbols at load time).
option(DEPVR_SHARED_LIBS "Build the exported modules as shared libraries" ON)
option(DEPVR_BUILD_INSTALL_TESTS "Test the installed package with the examples (Applications/Examples)" ON)

# Only the ITK components depvr uses: each one costs configure and link time.
set(DEPVR_ITK_COMPONENTS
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
  ITKVTK
  )
# The package's config finds ITK with the same list (CMake/depvrConfig.cmake.in).
find_package(ITK 5.2 REQUIRED COMPONENTS ${DEPVR_ITK_COMPONENTS})
include(${ITK_USE_FILE})
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Contraction of a*b+c into FMA could differ between two inlined copies of the same sample
# code; the single- and two-pass renderers must agree bit for bit, so it is off everywhere.
add_compile_options(-Wall -Wextra -ffp-contract=off)

include(CMake/depvrLibrary.cmake)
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

# Issue 22: install rules and the CMake package (depvrConfig.cmake, exported depvr:: targets).
include(CMake/depvrInstall.cmake)

# Issue 22: the API reference (make docs) and its completeness test.
include(CMake/depvrDocs.cmake)
