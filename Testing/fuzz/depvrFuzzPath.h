#ifndef depvrFuzzPath_h
#define depvrFuzzPath_h

#include <cstdio>
#include <string>
#include <unistd.h>

namespace depvr
{
namespace testing
{
/** prefix + the process id in ten digits: parallel fuzzers do not share a file, and every
 * process's path has the same length. The error messages quote the path, and libFuzzer counts
 * loop trips as coverage, so a pid of another length made a fixed-seed run explore differently
 * and fuzz-ci did not repeat itself. */
inline std::string
TemporaryPath(const char * prefix)
{
  char pid[16];
  std::snprintf(pid, sizeof(pid), "%010ld", static_cast<long>(::getpid()));
  return std::string(prefix) + pid;
}
} // namespace testing
} // namespace depvr

#endif
