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
    ${PROJECT_SOURCE_DIR}/Modules/Core/test/depvrITKErrorTextGTest.cxx
  LIBRARIES depvrCore)

depvr_add_gtest(depvrRenderingGTest
  SOURCES
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingImageFilterGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingSkippingGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrEmptySpaceGridGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrRayKernelGTest.cxx
    ${PROJECT_SOURCE_DIR}/Modules/Rendering/test/depvrDependentRenderingCancelGTest.cxx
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

# Issue 23: the Python package (Applications/Python/test, pytest) against the executable beside it.
# Its temporary files stay in the build tree: other tests clean /tmp.
if(TARGET _depvr)
  add_test(NAME depvr.python.Bindings
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python-tmp
            ${PROJECT_SOURCE_DIR}/Applications/Python/test)
  set_tests_properties(depvr.python.Bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEPVR_EXECUTABLE=$<TARGET_FILE:depvr>;TMPDIR=${CMAKE_CURRENT_BINARY_DIR}"
    TIMEOUT 300)
endif()
# Issue 25: the cohort workflow (Snakemake, Chromium, Slurm); see Testing/cohort/.
include(${PROJECT_SOURCE_DIR}/Testing/cohort/depvrCohortTests.cmake)
# Issue 22: the VTK bridge: the conversions and the camera (unit cases), and the bridge inside a
# render window under Xvfb against the executable (one case, three cameras).
if(TARGET depvrVTKBridge)
  find_package(VTK 9 COMPONENTS IOImage RenderingCore RenderingOpenGL2 InteractionStyle)
  add_executable(depvrVTKBridgeGTest ${PROJECT_SOURCE_DIR}/Modules/VTKBridge/test/depvrVTKBridgeGTest.cxx)
  target_link_libraries(depvrVTKBridgeGTest PRIVATE depvrVTKBridge depvrIO VTK::IOImage VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::InteractionStyle GTest::gtest GTest::gtest_main)
  vtk_module_autoinit(TARGETS depvrVTKBridgeGTest MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::IOImage)
  target_compile_definitions(depvrVTKBridgeGTest PRIVATE DEPVR_EXECUTABLE="$<TARGET_FILE:depvr>"
    DEPVR_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(depvrVTKBridgeGTest depvr)
  gtest_discover_tests(depvrVTKBridgeGTest TEST_FILTER "VTKImageConversion.*:VTKCameraPose.*"
    DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_test(NAME depvr.vtkbridge.VTKBridgeInRenderWindowMatchesCommandLine
    COMMAND xvfb-run -a $<TARGET_FILE:depvrVTKBridgeGTest> --gtest_filter=VTKBridgeInRenderWindow.*)
  set_tests_properties(depvr.vtkbridge.VTKBridgeInRenderWindowMatchesCommandLine PROPERTIES TIMEOUT 300)
endif()

# Issue 22: every installed header includes only installed headers, ITK's, VTK's and its
# dependencies' (none under a module's src/ or test/).
get_property(_depvr_headers GLOBAL PROPERTY DEPVR_INSTALLED_HEADERS)
string(REPLACE ";" "|" _depvr_headers "${_depvr_headers}")
add_test(NAME depvr.install.PublicHeadersIncludeOnlyPublicHeaders
  COMMAND ${CMAKE_COMMAND} "-DHEADERS=${_depvr_headers}" -P ${PROJECT_SOURCE_DIR}/Testing/depvrPublicHeaders.cmake)

# Issue 22: install into a prefix under the build tree, build the examples against it alone, run
# them against the command line (label install; a few minutes: it compiles three ITK programs).
if(DEPVR_BUILD_INSTALL_TESTS AND DEPVR_SHARED_LIBS AND TARGET depvrVTKBridge)
  add_test(NAME depvr.install.ExamplesBuildAgainstInstalledPackage
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR} "-DGENERATOR=${CMAKE_GENERATOR}"
            -P ${PROJECT_SOURCE_DIR}/Testing/depvrInstallExamples.cmake)
  set_tests_properties(depvr.install.ExamplesBuildAgainstInstalledPackage PROPERTIES LABELS install TIMEOUT 1200)
endif()
# Issue 19: the registration benchmark's first cases (the zero case and two random scanner-like
# PETs of ch2bet), depvr only, its TRE computed by the script from the known transform (about a
# minute); the whole table against elastix is scripts/benchmark-registration.py. 0.145 mm: met with
# the fixed image blurred to the PET's resolution and the outlier rejection (0.11 to 0.13 mm), not
# without the rejection (0.13 to 0.16 mm) nor without the blur (0.19 to 0.23 mm).
add_test(NAME depvr.register.RegistrationBenchmarkCasesWithinFourteenAndAHalfHundredthsOfAMillimetre
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/benchmark-registration.py --depvr $<TARGET_FILE:depvr>
          --cases 2 --skip-elastix --max-tre 0.145 --threads 2 --work ${CMAKE_CURRENT_BINARY_DIR}/registration-benchmark)
set_tests_properties(depvr.register.RegistrationBenchmarkCasesWithinFourteenAndAHalfHundredthsOfAMillimetre PROPERTIES TIMEOUT 900)
# depvr view (issue 24)
if(DEPVR_BUILD_VIEWER)
  # Under Xvfb (xvfb-run -a, the xcb platform): the window, scripted input, the command line.
  find_program(DEPVR_XVFB_RUN xvfb-run)
  add_executable(depvrViewerGTest ${PROJECT_SOURCE_DIR}/Applications/Viewer/test/depvrViewerGTest.cxx)
  target_link_libraries(depvrViewerGTest PRIVATE depvrViewerLib depvrApp Qt5::Test GTest::gtest)
  target_compile_definitions(depvrViewerGTest PRIVATE DEPVR_VIEWER_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}"
    DEPVR_VIEW_EXECUTABLE="$<TARGET_FILE:depvr-view>" DEPVR_EXECUTABLE="$<TARGET_FILE:depvr>")
  add_dependencies(depvrViewerGTest depvr depvr-view)
  if(DEPVR_XVFB_RUN)
    set_target_properties(depvrViewerGTest PROPERTIES CROSSCOMPILING_EMULATOR "${DEPVR_XVFB_RUN};-a")
    set(DEPVR_VIEWER_PLATFORM xcb)
  else()
    set(DEPVR_VIEWER_PLATFORM offscreen)
  endif()
  gtest_discover_tests(depvrViewerGTest DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120
    ENVIRONMENT "QT_QPA_PLATFORM=${DEPVR_VIEWER_PLATFORM};XDG_RUNTIME_DIR=${CMAKE_CURRENT_BINARY_DIR}/xdg-runtime")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/xdg-runtime)
  file(CHMOD ${CMAKE_CURRENT_BINARY_DIR}/xdg-runtime PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
endif()
# Issue 21: --tolerance's bound against the ground truth on volumes it was not calibrated on.
depvr_add_gtest(depvrToleranceGTest
  SOURCES ${PROJECT_SOURCE_DIR}/Testing/depvrToleranceGTest.cxx
  LIBRARIES depvrRendering depvrFusion depvrPhantom)
