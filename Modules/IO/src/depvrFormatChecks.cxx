// File-format checks made before ITK reads a file: what ITK's MetaImage reader would read past or
// overrun on (depvrIOInternal.h). NIfTI and Analyze are read by depvrNiftiReader.cxx.
#include "depvrIOInternal.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace depvr
{
namespace io_detail
{
namespace
{
/** MetaImage (.mha/.mhd) with uncompressed data, LOCAL or in one raw file: the bytes expected and
 * the bytes present. */
bool
MetaImageBytes(const std::string & path, uint64_t & expected, uint64_t & present)
{
  const std::string p = Lower(path);
  if (!EndsWith(p, ".mha") && !EndsWith(p, ".mhd"))
    return false;
  std::ifstream f(path, std::ios::binary);
  std::string line;
  uint64_t voxels = 1, channels = 1, bytes = 0, skipped = 0; // skipped: HeaderSize, the data file's own header
  bool compressed = false;
  while (std::getline(f, line))
  {
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      return false;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    key.erase(key.find_last_not_of(" \t\r") + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    if (key == "DimSize")
    {
      std::istringstream v(value);
      uint64_t n;
      voxels = 1;
      while (v >> n)
        voxels *= n;
    }
    else if (key == "ElementNumberOfChannels")
      channels = std::stoull(value);
    else if (key == "CompressedData")
      compressed = Lower(value) == "true";
    else if (key == "HeaderSize")
    {
      // -1: the data are the file's last bytes, whatever precedes them.
      const long long n = std::atoll(value.c_str());
      skipped = n > 0 ? static_cast<uint64_t>(n) : 0;
    }
    else if (key == "ElementType")
    {
      static const std::pair<const char *, uint64_t> sizes[] = {
        { "MET_CHAR", 1 },  { "MET_UCHAR", 1 }, { "MET_SHORT", 2 },    { "MET_USHORT", 2 },
        { "MET_INT", 4 },   { "MET_UINT", 4 },  { "MET_LONG", 4 },     { "MET_ULONG", 4 },
        { "MET_LONG_LONG", 8 }, { "MET_ULONG_LONG", 8 }, { "MET_FLOAT", 4 }, { "MET_DOUBLE", 8 } };
      for (const auto & s : sizes)
        if (value == s.first)
          bytes = s.second;
    }
    else if (key == "ElementDataFile")
    {
      if (compressed || bytes == 0)
        return false;
      expected = skipped + voxels * channels * bytes;
      struct stat st;
      if (value == "LOCAL")
      {
        const auto headerEnd = static_cast<uint64_t>(f.tellg());
        if (::stat(path.c_str(), &st) != 0)
          return false;
        present = static_cast<uint64_t>(st.st_size) - headerEnd;
        return true;
      }
      if (value.find(' ') != std::string::npos || value.find('%') != std::string::npos || value == "LIST")
        return false; // several data files
      const std::string data = value[0] == '/' ? value : DirectoryOf(path) + "/" + value;
      if (::stat(data.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
      {
        throw UserError(path, "data file '" + value + "' does not exist");
      }
      present = static_cast<uint64_t>(st.st_size);
      return true;
    }
  }
  return false;
}
} // namespace

/** A MetaImage header is ASCII text up to its ElementDataFile line: ITK's MetaIO overruns a heap
 * buffer on header lines with NUL or other bytes outside it (found by the ReadVolume fuzzer), so
 * such a header is refused before ITK parses it. */
void
CheckMetaImageHeaderText(const std::string & path)
{
  const std::string p = Lower(path);
  if (!EndsWith(p, ".mha") && !EndsWith(p, ".mhd"))
  {
    return;
  }
  std::ifstream f(path, std::ios::binary);
  std::string line;
  for (int number = 1; std::getline(f, line); ++number)
  {
    for (const char ch : line)
    {
      const unsigned char c = static_cast<unsigned char>(ch);
      if ((c < 0x20 && c != '\t' && c != '\r') || c >= 0x7f)
      {
        throw UserError(path, "MetaImage header line " + std::to_string(number) +
                                " is not text (byte " + std::to_string(c) + ")");
      }
    }
    const auto eq = line.find('=');
    std::string key = eq == std::string::npos ? line : line.substr(0, eq);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t\r") + 1);
    if (key == "ElementDataFile")
    {
      return; // the data follow
    }
  }
}

void
CheckDataLength(const std::string & path)
{
  uint64_t expected = 0, present = 0;
  if (MetaImageBytes(path, expected, present) && present < expected)
  {
    std::ostringstream msg;
    msg << "data is shorter than the header claims (" << present << " bytes, expected " << expected << ")";
    throw UserError(path, msg.str());
  }
}

} // namespace io_detail
} // namespace depvr
