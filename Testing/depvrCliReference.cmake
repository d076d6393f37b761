# docs/cli.md is the executable's --help (scripts/cli-reference.sh): fails when they disagree.
# cmake -DDEPVR=... -DSOURCE=... -DWORK=... -P depvrCliReference.cmake
execute_process(COMMAND bash ${SOURCE}/scripts/cli-reference.sh ${DEPVR}
  OUTPUT_FILE ${WORK}/cli-reference.md RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scripts/cli-reference.sh failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/cli-reference.md ${SOURCE}/docs/cli.md
  RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  execute_process(COMMAND diff -u ${SOURCE}/docs/cli.md ${WORK}/cli-reference.md)
  message(FATAL_ERROR "docs/cli.md differs from the executable's --help: run `make cli-doc` and commit it")
endif()
