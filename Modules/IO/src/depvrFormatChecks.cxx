// File-format checks made before ITK reads a file: what ITK's NIfTI and MetaImage readers would
// repair, read past or abort on (depvrIOInternal.h).
#include "depvrIOInternal.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <sys/stat.h>
#include <zlib.h>

namespace depvr
{
namespace io_detail
{
namespace
{
/** Reads the NIfTI header fields needed to know how many bytes of voxels must follow. Returns
 * false when the file is not an uncompressed single-file NIfTI we can check. */
bool
NiftiExpectedBytes(const std::string & path, uint64_t & expected, bool & pair)
{
  const std::string p = Lower(path);
  pair = EndsWith(p, ".hdr");
  if (!EndsWith(p, ".nii") && !pair)
  {
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  unsigned char h[544] = {};
  f.read(reinterpret_cast<char *>(h), sizeof(h));
  const auto got = static_cast<std::size_t>(f.gcount());
  auto i32 = [&](std::size_t o, bool swap) {
    uint32_t v;
    std::memcpy(&v, h + o, 4);
    return swap ? __builtin_bswap32(v) : v;
  };
  auto i16 = [&](std::size_t o, bool swap) {
    uint16_t v;
    std::memcpy(&v, h + o, 2);
    return static_cast<int16_t>(swap ? __builtin_bswap16(v) : v);
  };
  auto i64 = [&](std::size_t o, bool swap) {
    uint64_t v;
    std::memcpy(&v, h + o, 8);
    return static_cast<int64_t>(swap ? __builtin_bswap64(v) : v);
  };
  if (got < 348)
  {
    return false;
  }
  for (bool swap : { false, true })
  {
    const uint32_t sizeofHdr = i32(0, swap);
    if (sizeofHdr == 348)
    {
      const int16_t ndim = i16(40, swap);
      const int16_t bitpix = i16(72, swap);
      if (ndim < 1 || ndim > 7 || bitpix <= 0)
      {
        return false;
      }
      uint64_t voxels = 1;
      for (int d = 1; d <= ndim; ++d)
      {
        const int16_t n = i16(40 + 2 * d, swap);
        voxels *= static_cast<uint64_t>(std::max<int16_t>(n, 1));
      }
      uint32_t offBits = i32(108, swap);
      float offset;
      std::memcpy(&offset, &offBits, 4);
      // A garbage vox_offset (NaN, 1e30) must not be cast: that is undefined behaviour.
      if (!(offset >= 0.0f && offset < 1.8e19f))
      {
        return false; // ITK and CheckNiftiFile refuse such headers with their own message
      }
      expected = (pair ? 0 : static_cast<uint64_t>(offset)) + voxels * (bitpix / 8);
      return true;
    }
    if (sizeofHdr == 540 && got >= 540)
    {
      const int64_t ndim = i64(16, swap);
      const int16_t bitpix = i16(14, swap);
      if (ndim < 1 || ndim > 7 || bitpix <= 0)
      {
        return false;
      }
      uint64_t voxels = 1;
      for (int d = 1; d <= ndim; ++d)
      {
        voxels *= static_cast<uint64_t>(std::max<int64_t>(i64(16 + 8 * d, swap), 1));
      }
      const int64_t offset = i64(168, swap);
      expected = (pair ? 0 : static_cast<uint64_t>(std::max<int64_t>(0, offset))) + voxels * (bitpix / 8);
      return true;
    }
  }
  return false;
}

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
  bool pair = false;
  if (!NiftiExpectedBytes(path, expected, pair))
  {
    return; // compressed or other formats: the reader itself reports short data
  }
  std::string data = path;
  if (pair)
  {
    data = path.substr(0, path.size() - 4) + (path.compare(path.size() - 4, 4, ".HDR") == 0 ? ".IMG" : ".img");
  }
  struct stat st;
  if (::stat(data.c_str(), &st) != 0)
  {
    throw UserError(path, "its data file '" + data + "' is missing");
  }
  if (static_cast<uint64_t>(st.st_size) < expected)
  {
    std::ostringstream msg;
    msg << "data is shorter than the header claims (" << st.st_size << " bytes, expected " << expected << ")";
    throw UserError(path, msg.str());
  }
}

/** ITK's NIfTI reader repairs what it should refuse: zero or NaN pixdim become 1, and data
 * shorter than the header claims (a cut file, a truncated gzip stream) is read as zeros. The
 * raw header is checked here; returns the length in bytes the (decompressed) file must reach,
 * for CheckNiftiLength, or -1 when ITK's own checks apply. */
double
CheckNiftiHeader(const std::string & path)
{
  gzFile f = ::gzopen(path.c_str(), "rb"); // reads plain files as they are
  if (!f)
  {
    throw UserError(path, "cannot be opened");
  }
  unsigned char h[348];
  const int got = ::gzread(f, h, sizeof h);
  if (got != static_cast<int>(sizeof h))
  {
    ::gzclose(f);
    throw UserError(path, "NIfTI header is truncated");
  }
  int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, h, 4);
  const bool swap = sizeofHdr != 348;
  auto i16 = [&](int at) {
    uint16_t v;
    std::memcpy(&v, h + at, 2);
    if (swap)
      v = static_cast<uint16_t>((v >> 8) | (v << 8));
    return static_cast<int16_t>(v);
  };
  auto f32 = [&](int at) {
    uint32_t v;
    std::memcpy(&v, h + at, 4);
    if (swap)
      v = __builtin_bswap32(v);
    float x;
    std::memcpy(&x, &v, 4);
    return x;
  };
  if (swap && __builtin_bswap32(static_cast<uint32_t>(sizeofHdr)) != 348)
  {
    ::gzclose(f);
    return -1.0; // not NIfTI-1 (e.g. NIfTI-2): ITK's own checks apply
  }
  const int ndim = i16(40);
  const int bitpix = i16(72);
  double expected = f32(108); // vox_offset
  double voxels = 1.0;
  for (int d = 1; d <= ndim && d <= 7; ++d)
  {
    voxels *= std::max<int>(1, i16(40 + 2 * d));
  }
  for (int d = 1; d <= std::min(3, ndim); ++d)
  {
    const float spacing = f32(76 + 4 * d);
    if (!std::isfinite(spacing) || spacing == 0.0f)
    {
      ::gzclose(f);
      std::ostringstream msg;
      msg << "spacing (pixdim) " << spacing << " along axis " << d - 1 << " is not a positive number";
      throw UserError(path, msg.str());
    }
  }
  // The orientation: VNL aborts the process (assert_finite) on a NaN or infinite entry.
  // qfac (pixdim[0]), quatern_b..d and qoffset_x..z (256..276), srow_x..z (280..324).
  std::vector<int> orientation{ 76 };
  for (int at = 256; at <= 324; at += 4)
  {
    orientation.push_back(at);
  }
  for (int at : orientation)
  {
    if (!std::isfinite(f32(at)))
    {
      ::gzclose(f);
      throw UserError(path, "NIfTI orientation (qform/sform) holds a NaN or infinite number");
    }
  }
  ::gzclose(f);
  if (ndim < 1 || ndim > 7 || bitpix <= 0 || !(expected >= 0.0))
  {
    return -1.0; // ITK refuses these with its own message
  }
  return expected + voxels * bitpix / 8.0;
}

/** Whether the file starts with the gzip magic bytes. */
bool
IsGzip(const std::string & path)
{
  unsigned char magic[2] = { 0, 0 };
  FILE * f = std::fopen(path.c_str(), "rb");
  if (!f)
  {
    return false;
  }
  const std::size_t got = std::fread(magic, 1, 2, f);
  std::fclose(f);
  return got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

/** The (decompressed) file reaches `expected` bytes: a .nii.gz decompressed in full. */
void
CheckNiftiLength(const std::string & path, double expected)
{
  gzFile f = ::gzopen(path.c_str(), "rb");
  if (!f)
  {
    throw UserError(path, "cannot be opened");
  }
  double length = 0.0;
  std::vector<char> buffer(1 << 20);
  while (length < expected)
  {
    const int n = ::gzread(f, buffer.data(), static_cast<unsigned>(buffer.size()));
    if (n <= 0)
    {
      break;
    }
    length += n;
  }
  int error = Z_OK;
  ::gzerror(f, &error);
  ::gzclose(f);
  if (length < expected || (error != Z_OK && error != Z_STREAM_END))
  {
    std::ostringstream msg;
    // Doubles, not integers: a fuzzed vox_offset can exceed 2^64 (casting it was undefined).
    msg << std::setprecision(15) << "data is shorter than the header claims (" << length << " of " << expected
        << " bytes; a cut or truncated file?)";
    throw UserError(path, msg.str());
  }
}

} // namespace io_detail
} // namespace depvr
