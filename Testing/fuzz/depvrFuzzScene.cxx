// libFuzzer target: the scene JSON expansion, through RunMain with a scene file. The command
// line names a missing reference and an output in a missing directory, which override the
// scene, so a run never reads a volume or writes a file.
#include "depvrCommands.h"
#include "depvrFuzzPath.h"
#include <cstdio>
#include <iostream>
#include <string>
#include <unistd.h>

namespace
{
std::string g_Path;
}

extern "C" int
LLVMFuzzerInitialize(int *, char ***)
{
  std::cerr.rdbuf(nullptr);
  std::cout.rdbuf(nullptr); // --help in a scene
  g_Path = depvr::testing::TemporaryPath("/tmp/depvr-fuzz-scene-") + ".json";
  return 0;
}

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  FILE * f = std::fopen(g_Path.c_str(), "wb");
  if (!f)
    return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  const int status = depvr::RunMain({ "render", "--reference", "/nonexistent/r.nii", "--dependent",
                                      "/nonexistent/d.nii", "-o", "/nonexistent-depvr-fuzz/out.png", "--scene", g_Path });
  if (status == depvr::kExitInternalError)
    __builtin_trap(); // malformed scenes are user errors
  return 0;
}
