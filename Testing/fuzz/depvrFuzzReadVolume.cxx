// libFuzzer target: ReadVolume (the header checks, the memory limit and ITK's readers) on
// fuzzed bytes written to a temporary file; the first byte picks the extension. A file with
// 'DICM' at byte 128 is read as DICOM whatever its name (seeds dicom*): GDCM runs in child
// processes, whose crashes are refusals, so the fuzzer sees depvr's own DICOM code crash only.
#include "depvrFuzzPath.h"
#include "depvrVolumeIO.h"
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 1)
    return 0;
  static const char * extensions[] = { ".nii", ".nrrd", ".mha", ".nii.gz", ".nhdr", ".mhd" };
  const std::string path = depvr::testing::TemporaryPath("/tmp/depvr-fuzz-volume-") + extensions[data[0] % 6];
  FILE * f = std::fopen(path.c_str(), "wb");
  if (!f)
    return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  try
  {
    depvr::ReadVolume(path, uint64_t{ 64 } << 20); // a small limit keeps runs fast
  }
  catch (const depvr::UserError &)
  {
  }
  std::remove(path.c_str());
  return 0;
}
