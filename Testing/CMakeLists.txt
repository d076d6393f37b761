# GoogleTest suites: one executable per module (ITK-heavy translation units are expensive to
# compile, so tests of one module share one binary), registered case by case.
function(depvr_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/Testing)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

depvr_add_gtest(depvrCoreGTest
  SOURCES
    ${PROJECT_SOURCE_DIR}/Modules/Core/test/depvrTransferFunctionGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Core/test/depvrCameraGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Core/test/depvrVolumeStatisticsGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Core/test/depvrBackgroundEstimateGTest.cxx
  LIBRARIES depvrCore)

depvr_add_gtest(depvrRenderingGTest
  SOURCES
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingImageFilterGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingSkippingGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrEmptySpaceGridGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrRayKernelGTest.cxx
  LIBRARIES depvrRendering depvrPhantom)

depvr_add_gtest(depvrFusionGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Fusion/test/depvrFusionGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Fusion/test/depvrColorScienceGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Fusion/test/depvrPerceptualColorMapGTest.cxx
  LIBRARIES depvrFusion)

depvr_add_gtest(depvrPhantomGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Phantom/test/depvrPotsPhantomGTest.cxx
  LIBRARIES depvrPhantom)

depvr_add_gtest(depvrIOGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/IO/test/depvrVolumeIOGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/IO/test/depvrVolumeReaderGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/IO/test/depvrNiftiReaderGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/IO/test/depvrDicomReaderGTest.cxx
  LIBRARIES depvrIO)
find_package(ZLIB REQUIRED)
target_link_libraries(depvrIOGTest PRIVATE ZLIB::ZLIB) # the NIfTI tests write .nii.gz themselves
# The DICOM tests also drive the child process helper, private to the module.
target_include_directories(depvrIOGTest PRIVATE ${PROJECT_SOURCE_DIR}/Modules/IO/src)

depvr_add_gtest(depvrCommandLineGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Testing/depvrCommandLineGTest.cxx
  LIBRARIES depvrApp)

# The executable itself, as a user runs it: exit statuses and the error line.
add_test(NAME depvr.cli.NoArgumentsIsUsageError
  COMMAND ${CMAKE_COMMAND} -DDEPVR=$<TARGET_FILE:depvr> -P ${PROJECT_SOURCE_DIR}/Testing/depvrExitStatus.cmake)

# Micro-benchmarks (not tests): build/bin/depvrKernelBenchmark.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(depvrKernelBenchmark ${PROJECT_SOURCE_DIR}/Testing/benchmarks/depvrKernelBenchmark.cxx)
  target_link_libraries(depvrKernelBenchmark PRIVATE depvrRendering benchmark::benchmark)
endif()

add_test(NAME depvr.bench.VTKRunsSideBySideUnderXvfb
  COMMAND ${CMAKE_COMMAND} -DDEPVR=$<TARGET_FILE:depvr> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
          -P ${PROJECT_SOURCE_DIR}/Testing/depvrBenchVTK.cmake)
depvr_add_gtest(depvrRegistrationGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Registration/test/depvrRigidRegistrationGTest.cxx
  LIBRARIES depvrRegistration depvrRendering)

depvr_add_gtest(depvrPreprocessingGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Preprocessing/test/depvrPreprocessingGTest.cxx
  LIBRARIES depvrPreprocessing)

depvr_add_gtest(depvrSimulatedPETGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Phantom/test/depvrSimulatedPETGTest.cxx
  LIBRARIES depvrPhantom depvrIO)

# Reader errors through the command line, and the real pair (mricron-data) end to end: the latter
# is labelled slow (about 10 s: simulation, registration, a small render).
add_executable(depvrRealDataGTest ${PROJECT_SOURCE_DIR}/Testing/depvrRealDataGTest.cxx)
target_link_libraries(depvrRealDataGTest PRIVATE depvrApp GTest::gtest GTest::gtest_main)
gtest_discover_tests(depvrRealDataGTest TEST_FILTER "GeometryErrors.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
gtest_discover_tests(depvrRealDataGTest TEST_FILTER "RealData.*" DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 600 LABELS slow)

# Issue 5: the stress matrix and convergence study (label stress), bad input and determinism
# through the command line, and a leak check of repeated renders.
add_executable(depvrStressGTest ${PROJECT_SOURCE_DIR}/Testing/depvrStressGTest.cxx
  ${PROJECT_SOURCE_DIR}/Testing/depvrConvergenceGTest.cxx ${PROJECT_SOURCE_DIR}/Testing/depvrLeakGTest.cxx
  ${PROJECT_SOURCE_DIR}/Testing/depvrFuzzRegressionGTest.cxx)
target_link_libraries(depvrStressGTest PRIVATE depvrRendering depvrIO GTest::gtest GTest::gtest_main)
target_include_directories(depvrStressGTest PRIVATE ${PROJECT_SOURCE_DIR}/Testing)
gtest_discover_tests(depvrStressGTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS stress)

find_package(ZLIB REQUIRED)
add_executable(depvrRobustnessGTest ${PROJECT_SOURCE_DIR}/Testing/depvrBadInputGTest.cxx
  ${PROJECT_SOURCE_DIR}/Testing/depvrDeterminismGTest.cxx)
target_link_libraries(depvrRobustnessGTest PRIVATE depvrApp GTest::gtest GTest::gtest_main ZLIB::ZLIB)
gtest_discover_tests(depvrRobustnessGTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

option(DEPVR_BUILD_FUZZERS "Build the libFuzzer targets (clang)" OFF)
if(DEPVR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

add_test(NAME depvr.bench.TwoHundredFramesLeakNothing
  COMMAND ${CMAKE_COMMAND} -DDEPVR=$<TARGET_FILE:depvr> -DWORK=${CMAKE_CURRENT_BINARY_DIR}
          -P ${PROJECT_SOURCE_DIR}/Testing/depvrBenchLeak.cmake)
set_tests_properties(depvr.bench.TwoHundredFramesLeakNothing PROPERTIES LABELS slow)

# Issue 6: cutting, search depth, comparison compositings, picking, cursor, slices.
depvr_add_gtest(depvrExploreGTest
  SOURCES
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingExploreGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Fusion/test/depvrOrthoSliceGTest.cxx
  LIBRARIES depvrRendering depvrFusion)

depvr_add_gtest(depvrExploreCommandLineGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Testing/depvrExploreCommandLineGTest.cxx
  LIBRARIES depvrApp)

# Issue 26: the command reference is the executable's own --help.
add_test(NAME depvr.docs.CliReferenceMatchesHelp
  COMMAND ${CMAKE_COMMAND} -DDEPVR=$<TARGET_FILE:depvr> -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}
          -P ${PROJECT_SOURCE_DIR}/Testing/depvrCliReference.cmake)

# Issue 20: what nibabel and pydicom read from the files Debian ships (their test data, mricron-data),
# written by an independent Python script at test time; the corpus tests compare depvr's reader
# with it (fixture "corpus"). Debian's python3, not whatever python3 comes first on PATH.
add_test(NAME depvr.corpus.ExpectedFromNibabelAndPydicom
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/Testing/corpus/depvr_corpus_expected.py
          ${CMAKE_CURRENT_BINARY_DIR}/corpus/expected.json --synth ${CMAKE_CURRENT_BINARY_DIR}/corpus/synth)
set_tests_properties(depvr.corpus.ExpectedFromNibabelAndPydicom PROPERTIES FIXTURES_SETUP corpus)

# Issue 28: the render description shared by every front end, tested without the command line
# (and against its messages).
depvr_add_gtest(depvrSceneGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Modules/Scene/test/depvrRenderDescriptionGTest.cxx
  LIBRARIES depvrApp)

# The corpus tests: depvr's reader against those records (one case per kind of file).
add_executable(depvrCorpusGTest ${PROJECT_SOURCE_DIR}/Testing/depvrCorpusGTest.cxx)
target_link_libraries(depvrCorpusGTest PRIVATE depvrIO nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(depvrCorpusGTest PRIVATE ${PROJECT_SOURCE_DIR}/Testing)
target_compile_definitions(depvrCorpusGTest PRIVATE DEPVR_CORPUS_EXPECTED="${CMAKE_CURRENT_BINARY_DIR}/corpus/expected.json")
gtest_discover_tests(depvrCorpusGTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED corpus)

# Issue 20, DICOM: depvr against the records of pydicom's and nibabel's DICOM test data (above);
# the in-process reads, `info` through RunMain, and the executable on the files that aborted it.
add_executable(depvrDicomCorpusGTest ${PROJECT_SOURCE_DIR}/Testing/depvrDicomCorpusGTest.cxx)
target_link_libraries(depvrDicomCorpusGTest PRIVATE depvrApp GTest::gtest GTest::gtest_main ZLIB::ZLIB)
target_include_directories(depvrDicomCorpusGTest PRIVATE ${PROJECT_SOURCE_DIR}/Testing)
target_compile_definitions(depvrDicomCorpusGTest PRIVATE
  DEPVR_CORPUS_EXPECTED="${CMAKE_CURRENT_BINARY_DIR}/corpus/expected.json" DEPVR_EXECUTABLE="$<TARGET_FILE:depvr>")
add_dependencies(depvrDicomCorpusGTest depvr)
gtest_discover_tests(depvrDicomCorpusGTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED corpus)

# Issue 21: --tolerance's bound against the ground truth on volumes it was not calibrated on.
depvr_add_gtest(depvrToleranceGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Testing/depvrToleranceGTest.cxx
  LIBRARIES depvrRendering depvrFusion depvrPhantom)
