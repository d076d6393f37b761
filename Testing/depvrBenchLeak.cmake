# A 200-frame turntable under valgrind's memcheck: no definitely or indirectly lost blocks, and
# nothing still allocated at exit (so nothing grows with the number of frames).
set(dir ${WORK}/benchleak)
file(REMOVE_RECURSE ${dir})
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${DEPVR} phantom pots --output-dir ${dir} --size 16 --tolerance 1e-3
  RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "phantom failed: ${status}")
endif()
execute_process(COMMAND valgrind --error-exitcode=3 --leak-check=full --errors-for-leak-kinds=definite,indirect
  ${DEPVR} bench --reference ${dir}/reference.nii.gz --dependent ${dir}/dependent.nii.gz --size 24x24
  --frames 200 --threads 2
  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "valgrind reports leaks or errors (${status}): ${err}")
endif()
if(NOT err MATCHES "in use at exit: 0 bytes in 0 blocks")
  message(FATAL_ERROR "memory still in use at exit: ${err}")
endif()
