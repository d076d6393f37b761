// depvr view: runs the viewer, depvr-view, from beside this executable with the same arguments, so
// that the command line itself links no Qt (docs/viewer.md).
#include "depvrCommands.h"
#include "depvrError.h"
#include <cerrno>
#include <climits>
#include <cstring>
#include <unistd.h>

namespace depvr
{
std::string
ViewerExecutablePath()
{
  char self[PATH_MAX + 1];
  const ssize_t n = ::readlink("/proc/self/exe", self, PATH_MAX);
  if (n <= 0)
    return "depvr-view";
  std::string path(self, static_cast<std::size_t>(n));
  const auto slash = path.find_last_of('/');
  return (slash == std::string::npos ? std::string() : path.substr(0, slash + 1)) + "depvr-view";
}

int
RunView(const std::vector<std::string> & args)
{
  const std::string viewer = ViewerExecutablePath();
  if (::access(viewer.c_str(), X_OK) != 0)
    throw UserError("view", "the viewer is not built: no executable " + viewer +
                              " (configure with Qt 5 and -DDEPVR_BUILD_VIEWER=ON)");
  std::vector<char *> argv;
  argv.push_back(const_cast<char *>(viewer.c_str()));
  for (const std::string & a : args)
    argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(viewer.c_str(), argv.data());
  throw UserError("view", "cannot run " + viewer + ": " + std::strerror(errno));
}
} // namespace depvr
