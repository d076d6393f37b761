// Output paths, checked before any work is done: extensions, directories, and outputs that
// would overwrite an input or each other (depvrVolumeIO.h).
#include "depvrVolumeIO.h"
#include "depvrIOInternal.h"

#include <algorithm>
#include <climits>
#include <cstdlib>
#include <sys/stat.h>
#include <unistd.h>

namespace depvr
{
using io_detail::DirectoryOf;
using io_detail::EndsWith;
using io_detail::Lower;

bool
IsMapPath(const std::string & path)
{
  const std::string p = Lower(path);
  // Not .mhd: its data go to a second file, which the write-then-rename of the outputs left
  // behind under its temporary name.
  return EndsWith(p, ".nrrd") || EndsWith(p, ".mha") || EndsWith(p, ".nii") || EndsWith(p, ".nii.gz");
}

bool
IsNiftiPath(const std::string & path)
{
  const std::string p = Lower(path);
  return EndsWith(p, ".nii") || EndsWith(p, ".nii.gz");
}

bool
IsPicturePath(const std::string & path)
{
  return EndsWith(Lower(path), ".png");
}

namespace
{
void
CheckWritable(const std::string & path, const std::string & option)
{
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
  {
    throw UserError(option, "'" + path + "' is a directory");
  }
  const std::string dir = DirectoryOf(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
  {
    throw UserError(option, "directory '" + dir + "' does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0)
  {
    throw UserError(option, "directory '" + dir + "' is not writable");
  }
}
} // namespace

void
CheckOutputPath(const std::string & path, const std::string & option, bool allowPicture, bool allowMap)
{
  if (path.empty())
  {
    throw UserError(option, "empty file name");
  }
  const bool picture = IsPicturePath(path);
  const bool map = IsMapPath(path);
  if (!(picture && allowPicture) && !(map && allowMap))
  {
    std::string expected = allowPicture && allowMap ? ".png, .nrrd, .mha, .nii or .nii.gz"
                                                    : (allowPicture ? ".png" : ".nrrd, .mha, .nii or .nii.gz");
    throw UserError(option, "'" + path + "' has an unsupported extension, expected " + expected);
  }
  CheckWritable(path, option);
}

std::string
ResolvedPath(const std::string & path)
{
  char buffer[PATH_MAX];
  if (::realpath(path.c_str(), buffer))
  {
    return buffer;
  }
  const auto slash = path.find_last_of('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (!name.empty() && name != "." && name != ".." && ::realpath(DirectoryOf(path).c_str(), buffer))
  {
    const std::string dir = buffer;
    return dir == "/" ? "/" + name : dir + "/" + name;
  }
  return path;
}

void
CheckDistinctOutputs(const std::vector<NamedOutput> & outputs, const std::vector<std::string> & inputs)
{
  std::vector<std::string> in;
  for (const std::string & path : inputs)
  {
    if (!path.empty())
    {
      in.push_back(ResolvedPath(path));
    }
  }
  std::vector<std::string> seen;
  for (const NamedOutput & out : outputs)
  {
    struct stat st;
    if (::stat(out.Path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    {
      throw UserError(out.Option, "'" + out.Path + "' is a directory");
    }
    const std::string f = ResolvedPath(out.Path);
    if (std::find(in.begin(), in.end(), f) != in.end())
    {
      throw UserError(out.Option, "'" + out.Path + "' would overwrite an input");
    }
    if (std::find(seen.begin(), seen.end(), f) != seen.end())
    {
      throw UserError(out.Option, "'" + out.Path + "' is written twice (as another output or its sidecar)");
    }
    seen.push_back(f);
  }
}


void
CheckTransformOutputPath(const std::string & path, const std::string & option)
{
  const std::string p = Lower(path);
  if (path.empty() || !(EndsWith(p, ".tfm") || EndsWith(p, ".txt")))
  {
    throw UserError(option, "'" + path + "' has an unsupported extension, expected .tfm or .txt (ITK transform file)");
  }
  CheckWritable(path, option);
}

void
CheckJsonOutputPath(const std::string & path, const std::string & option)
{
  if (path.empty() || !EndsWith(Lower(path), ".json"))
  {
    throw UserError(option, "'" + path + "' has an unsupported extension, expected .json");
  }
  CheckWritable(path, option);
}

} // namespace depvr
