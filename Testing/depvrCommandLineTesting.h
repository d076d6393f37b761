#ifndef depvrCommandLineTesting_h
#define depvrCommandLineTesting_h

// What the command-line tests share: temporary directories, file checks, and running RunMain
// in-process with stdout and stderr captured.

#include "depvrCommands.h"
#include "gtest/gtest.h"
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace depvr
{
namespace testing
{
inline std::string
TempDir()
{
  char pattern[] = "/tmp/depvrTestXXXXXX";
  return ::mkdtemp(pattern);
}

inline bool
Exists(const std::string & path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

inline int
CountFiles(const std::string & dir)
{
  int n = 0;
  DIR * d = ::opendir(dir.c_str());
  while (dirent * e = ::readdir(d))
    n += std::string(e->d_name) != "." && std::string(e->d_name) != "..";
  ::closedir(d);
  return n;
}

inline std::string
ReadAll(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result
{
  int Status;
  std::string Out, Err;
};

/** RunMain with stdout and stderr captured. */
inline Result
RunCommand(const std::vector<std::string> & args)
{
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  const int status = RunMain(args);
  std::string out = ::testing::internal::GetCapturedStdout();
  return { status, out, ::testing::internal::GetCapturedStderr() };
}

} // namespace testing
} // namespace depvr

#endif
