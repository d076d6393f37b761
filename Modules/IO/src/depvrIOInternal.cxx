// Helpers shared by the files of the IO module (depvrIOInternal.h).
#include "depvrIOInternal.h"
#include "depvrITKErrorText.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace depvr
{
namespace io_detail
{
std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool
EndsWith(const std::string & s, const std::string & suffix)
{
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/** The first line of an ITK exception, without the prefix, addresses and file and line noise. */
std::string
Describe(const itk::ExceptionObject & e)
{
  return ITKErrorText(e, "cannot be read");
}

void
CheckReadableFile(const std::string & path)
{
  struct stat st;
  if (path.empty())
  {
    throw UserError("input", "empty file name");
  }
  if (::stat(path.c_str(), &st) != 0)
  {
    throw UserError(path, std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode))
  {
    throw UserError(path, "is a directory, expected a file");
  }
  if (::access(path.c_str(), R_OK) != 0)
  {
    throw UserError(path, std::strerror(errno));
  }
  if (st.st_size == 0)
  {
    throw UserError(path, "file is empty");
  }
}

std::string
DirectoryOf(const std::string & path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos)
  {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string
BaseName(const std::string & path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool
IsDirectory(const std::string & path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

QuietStderr::QuietStderr()
{
  std::fflush(stderr);
  m_Saved = ::dup(STDERR_FILENO);
  const int null = ::open("/dev/null", O_WRONLY);
  if (m_Saved >= 0 && null >= 0)
  {
    ::dup2(null, STDERR_FILENO);
  }
  if (null >= 0)
  {
    ::close(null);
  }
}

QuietStderr::~QuietStderr()
{
  std::fflush(stderr);
  if (m_Saved >= 0)
  {
    ::dup2(m_Saved, STDERR_FILENO);
    ::close(m_Saved);
  }
}

} // namespace io_detail
} // namespace depvr
