# Issue 25: the cohort workflow end to end (Snakemake, the report in headless Chromium, Slurm).
# Cost here (2 cores at load average 12): front 9 s, simulate 5 s, local 79 s, Slurm 71 s.
set(_cohort ${PROJECT_SOURCE_DIR}/Testing/cohort)
set(_cohort_data ${CMAKE_CURRENT_BINARY_DIR}/cohort-data)
set(_cohort_local ${CMAKE_CURRENT_BINARY_DIR}/cohort-local)
add_test(NAME depvr.cohort.FrontRefusesBadInputWithOneLine
  COMMAND bash ${_cohort}/cohort-front-test.sh $<TARGET_FILE:depvr> ${CMAKE_CURRENT_BINARY_DIR}/cohort-front)
add_test(NAME depvr.cohort.SimulateWritesATinyBIDSCohort
  COMMAND bash ${_cohort}/cohort-simulate-test.sh $<TARGET_FILE:depvr> ${_cohort_data})
add_test(NAME depvr.cohort.LocalRunIsIncrementalSameBytesAndKeepsGoing
  COMMAND bash ${_cohort}/cohort-local-test.sh $<TARGET_FILE:depvr> ${_cohort_data} ${_cohort_local}
          ${PROJECT_SOURCE_DIR})
add_test(NAME depvr.cohort.SlurmRunEqualsLocalRun
  COMMAND bash ${_cohort}/cohort-slurm-test.sh $<TARGET_FILE:depvr> ${_cohort_data} ${_cohort_local}
          ${CMAKE_CURRENT_BINARY_DIR}/cohort-slurm ${PROJECT_SOURCE_DIR})
set_tests_properties(depvr.cohort.SimulateWritesATinyBIDSCohort PROPERTIES
  FIXTURES_SETUP depvrCohortData LABELS "cohort;slow" TIMEOUT 300)
set_tests_properties(depvr.cohort.LocalRunIsIncrementalSameBytesAndKeepsGoing PROPERTIES
  FIXTURES_REQUIRED depvrCohortData FIXTURES_SETUP depvrCohortLocal LABELS "cohort;slow" TIMEOUT 600
)
set_tests_properties(depvr.cohort.SlurmRunEqualsLocalRun PROPERTIES
  FIXTURES_REQUIRED "depvrCohortData;depvrCohortLocal" LABELS "cohort;slurm;slow" TIMEOUT 600
  SKIP_RETURN_CODE 77)
set_tests_properties(depvr.cohort.FrontRefusesBadInputWithOneLine PROPERTIES LABELS cohort TIMEOUT 120)
