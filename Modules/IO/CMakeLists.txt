depvr_add_library(IO SOURCES
  src/depvrIOInternal.cxx
  src/depvrVolumeIO.cxx
  src/depvrFormatChecks.cxx
  src/depvrNiftiHeader.cxx
  src/depvrNiftiReader.cxx
  src/depvrDicomSeries.cxx
  src/depvrDicomGeometry.cxx
  src/depvrDicomFile.cxx
  src/depvrChildProcess.cxx
  src/depvrTransformIO.cxx
  src/depvrOutputPaths.cxx
  src/depvrAtomicOutputs.cxx
  )
target_link_libraries(depvrIO PUBLIC depvrCore)
# zlib: depvr reads .nii.gz and .hdr/.img.gz itself (depvrNiftiReader.cxx).
find_package(ZLIB REQUIRED)
target_link_libraries(depvrIO PRIVATE ZLIB::ZLIB)
# DICOM: GDCM (ITK's copy of Debian's libgdcm) parses and decodes in child processes only
# (depvrDicomInternal.h); nlohmann_json carries a file's header from the child.
target_link_libraries(depvrIO PRIVATE nlohmann_json::nlohmann_json)
