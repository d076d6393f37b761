# Issue 22: the installed package as an outsider uses it. Installs the build into a temporary
# prefix, checks the version file's answers, builds the three examples against the prefix alone
# (CMAKE_PREFIX_PATH=prefix, no path into the source or build tree), runs examples 1 and 3 and
# compares their files with the installed executable's, byte for byte, and example 2 under Xvfb.
# Arguments: BUILD (the build tree), SOURCE, WORK, GENERATOR.
set(prefix ${WORK}/install/prefix)
set(work ${WORK}/install)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "'${cmd}' failed (${status}):\n${out}\n${err}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f lib/libdepvrCore.so.0.2 lib/libdepvrScene.so include/depvr-0.2/depvrCamera.h
          include/depvr-0.2/vtkDependentRenderingFilter.h lib/cmake/depvr-0.2/depvrConfig.cmake
          lib/cmake/depvr-0.2/depvrConfigVersion.cmake lib/cmake/depvr-0.2/depvrTargets.cmake bin/depvr)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/depvr-0.2/depvrIOInternal.h OR EXISTS ${prefix}/include/depvr-0.2/depvrTestVolumes.h)
  message(FATAL_ERROR "a private or test header is installed")
endif()
# The installed executable finds its libraries in ../lib (RUNPATH $ORIGIN/../lib), not the build's.
execute_process(COMMAND readelf -d ${prefix}/bin/depvr OUTPUT_VARIABLE dyn)
if(NOT dyn MATCHES "R(UN)?PATH[^\n]*\\[\\$ORIGIN/../lib\\]")
  message(FATAL_ERROR "bin/depvr's RUNPATH is not $ORIGIN/../lib:\n${dyn}")
endif()
execute_process(COMMAND readelf -d ${prefix}/lib/libdepvrCore.so OUTPUT_VARIABLE dyn)
if(NOT dyn MATCHES "SONAME[^\n]*\\[libdepvrCore.so.0.2\\]")
  message(FATAL_ERROR "libdepvrCore.so's SONAME is not libdepvrCore.so.0.2:\n${dyn}")
endif()
run(${prefix}/bin/depvr --version)

# The version file: 0.2 is accepted, 0.1, 0.3 and 1.0 are not (0.x: one minor version, one API).
foreach(request 0.1 0.2 0.3 1.0)
  set(dir ${work}/version-${request})
  file(MAKE_DIRECTORY ${dir})
  file(WRITE ${dir}/CMakeLists.txt "cmake_minimum_required(VERSION 3.16)\nproject(v LANGUAGES C CXX)\nfind_package(depvr ${request} REQUIRED)\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${dir} -B ${dir}/build -DCMAKE_PREFIX_PATH=${prefix}
    RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
  if(request STREQUAL "0.2" AND NOT status EQUAL 0)
    message(FATAL_ERROR "find_package(depvr 0.2) failed:\n${err}")
  elseif(NOT request STREQUAL "0.2" AND (status EQUAL 0 OR NOT err MATCHES "version"))
    message(FATAL_ERROR "find_package(depvr ${request}) was not refused for its version (status ${status}):\n${err}")
  endif()
endforeach()

# The examples, configured from copies outside the source tree, against the prefix only: one
# configure for the three (each is also a project of its own, as docs/library.md builds them).
file(WRITE ${work}/src/CMakeLists.txt "cmake_minimum_required(VERSION 3.16)\nproject(depvrExamples LANGUAGES C CXX)\n")
foreach(example ITKPipeline PreprocessingPipeline VTKViewer)
  file(COPY ${SOURCE}/Applications/Examples/${example} DESTINATION ${work}/src)
  file(APPEND ${work}/src/CMakeLists.txt "add_subdirectory(${example})\n")
endforeach()
run(${CMAKE_COMMAND} -S ${work}/src -B ${work}/build -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix})
file(STRINGS ${work}/build/CMakeCache.txt cache REGEX "^depvr_DIR")
if(NOT cache MATCHES "${prefix}/")
  message(FATAL_ERROR "the examples found depvr elsewhere: ${cache}")
endif()
run(${CMAKE_COMMAND} --build ${work}/build -j 2)

set(depvr ${prefix}/bin/depvr)
run(${depvr} phantom pots --output-dir ${work}/pots --size 32)
set(ref ${work}/pots/reference.nii.gz)
set(dep ${work}/pots/dependent.nii.gz)

# 1: read, register, render, fuse, against `depvr register` + `depvr render --transform`.
# One thread for both registrations: with several, Mattes MI's sums are added in a varying order and
# two runs of `depvr register` differ in the last digits of the transform (and in a few pixels).
run(${CMAKE_COMMAND} -E env ITK_GLOBAL_DEFAULT_NUMBER_OF_THREADS=1
    ${work}/build/ITKPipeline/depvrITKPipeline ${ref} ${dep} ${work}/ex1.png ${work}/ex1-depth.nrrd)
run(${depvr} register --fixed ${ref} --moving ${dep} -o ${work}/cli1.tfm --threads 1)
run(${depvr} render --reference ${ref} --dependent ${dep} --transform ${work}/cli1.tfm -o ${work}/cli1.png
    --output-depth ${work}/cli1-depth.nrrd --size 256x256 --azimuth 30 --elevation 15)
foreach(pair "ex1.png;cli1.png" "ex1-depth.nrrd;cli1-depth.nrrd")
  list(GET pair 0 a)
  list(GET pair 1 b)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${work}/${a} ${work}/${b} RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "example 1's ${a} differs from the command line's ${b}")
  endif()
endforeach()

# 3: window/level and gradient weighting as ITK stages before the renderer.
run(${work}/build/PreprocessingPipeline/depvrPreprocessingPipeline ${ref} ${dep} ${work}/ex3.png)
run(${depvr} render --reference ${ref} --dependent ${dep} -o ${work}/cli3.png --size 200x160 --elevation 25
    --ref-window 0.2,1 --gradient-weight 0.5)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${work}/ex3.png ${work}/cli3.png RESULT_VARIABLE differ)
if(differ)
  message(FATAL_ERROR "example 3's picture differs from the command line's")
endif()

# 2: the interactive window, closed by its timer after a second, under Xvfb.
run(xvfb-run -a ${work}/build/VTKViewer/depvrVTKViewer ${ref} ${dep} 1)
message(STATUS "installed package, examples 1 and 3 equal the command line, example 2 ran")
