# The cohort workflow (issue 25): Snakemake files and standard-library Python helpers, installed
# beside the executable's prefix where 'depvr cohort' looks for them (bin/../share/depvr/cohort).
install(FILES Snakefile DESTINATION share/depvr/cohort)
install(DIRECTORY rules scenes profiles DESTINATION share/depvr/cohort)
install(DIRECTORY scripts/ DESTINATION share/depvr/cohort/scripts
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
