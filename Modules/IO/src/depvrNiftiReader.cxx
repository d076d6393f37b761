// NIfTI-1, NIfTI-2 and Analyze 7.5 voxels read by depvr itself (depvrIOInternal.h): the frame
// asked for, as float, scaled in double, NaN and infinities kept; a cut file refused as short.
// The header, its geometry and its scaling are read by depvrNiftiHeader.cxx.
#include "depvrIOInternal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <sys/stat.h>
#include <zlib.h>

namespace depvr
{
namespace io_detail
{
namespace
{
constexpr double kFloatMax = static_cast<double>(std::numeric_limits<float>::max());

uint64_t
TotalBytes(const NiftiLayout & p)
{
  uint64_t voxels = 1;
  for (uint64_t n : p.Size)
  {
    if (n > (uint64_t{ 1 } << 62) / voxels)
      return std::numeric_limits<uint64_t>::max();
    voxels *= n;
  }
  const uint64_t most = std::numeric_limits<uint64_t>::max();
  return voxels > (most - p.Offset) / p.TypeBytes ? most : p.Offset + voxels * p.TypeBytes;
}

/** An uncompressed data file holds at least what the header claims (stat, no read). */
void
CheckPlainLength(const std::string & path, const NiftiLayout & p)
{
  if (IsGzipFile(p.DataPath))
    return;
  struct stat st;
  if (::stat(p.DataPath.c_str(), &st) != 0)
    throw UserError(path, "its data file '" + p.DataPath + "' is missing");
  const uint64_t expected = TotalBytes(p);
  if (static_cast<uint64_t>(st.st_size) < expected)
  {
    std::ostringstream msg;
    msg << "data is shorter than the header claims (" << st.st_size << " bytes, expected ";
    if (expected == std::numeric_limits<uint64_t>::max())
      msg << "more than 2^64)";
    else
      msg << expected << ")";
    throw UserError(path, msg.str());
  }
}

template <typename T, bool Swap>
T
Load(const unsigned char * at)
{
  unsigned char b[sizeof(T)];
  std::memcpy(b, at, sizeof(T));
  if (Swap)
    std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

/** Stored -> float, scaled in double; returns how many values are finite in double but beyond
 * float (they would become infinite, which renders as empty). The file's own infinities stay. */
template <typename T, bool Swap>
std::size_t
Convert(const unsigned char * in, std::size_t n, bool scaled, double slope, double intercept, float * out)
{
  std::size_t beyond = 0;
  if (!scaled && sizeof(T) < 8)
  {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = static_cast<float>(Load<T, Swap>(in + i * sizeof(T))); // exact, or float's own value
    return 0;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const double x = scaled ? static_cast<double>(Load<T, Swap>(in + i * sizeof(T))) * slope + intercept
                            : static_cast<double>(Load<T, Swap>(in + i * sizeof(T)));
    const bool fits = !(std::abs(x) > kFloatMax) || !std::isfinite(x);
    out[i] = fits ? static_cast<float>(x) : (x > 0 ? 1.0f : -1.0f) * std::numeric_limits<float>::infinity();
    beyond += !fits;
  }
  return beyond;
}

template <typename T>
std::size_t
ConvertAs(const NiftiLayout & p, const unsigned char * in, std::size_t n, bool scaled, double s, double c,
          float * out)
{
  return p.Swap ? Convert<T, true>(in, n, scaled, s, c, out) : Convert<T, false>(in, n, scaled, s, c, out);
}

/** Voxels stored -> float (DESIGN.md 5): value = slope * stored + intercept in double. */
std::size_t
ConvertVoxels(const NiftiLayout & p, const VolumeHeader & h, const unsigned char * in, std::size_t n,
              float * out)
{
  const bool scaled = h.ScalingFrom != "none" && !(h.Slope == 1.0 && h.Intercept == 0.0);
  const double s = h.Slope, c = h.Intercept;
  switch (p.DataType)
  {
    case 2: return ConvertAs<uint8_t>(p, in, n, scaled, s, c, out);
    case 256: return ConvertAs<int8_t>(p, in, n, scaled, s, c, out);
    case 4: return ConvertAs<int16_t>(p, in, n, scaled, s, c, out);
    case 512: return ConvertAs<uint16_t>(p, in, n, scaled, s, c, out);
    case 8: return ConvertAs<int32_t>(p, in, n, scaled, s, c, out);
    case 768: return ConvertAs<uint32_t>(p, in, n, scaled, s, c, out);
    case 1024: return ConvertAs<int64_t>(p, in, n, scaled, s, c, out);
    case 1280: return ConvertAs<uint64_t>(p, in, n, scaled, s, c, out);
    case 16: return ConvertAs<float>(p, in, n, scaled, s, c, out);
    default: return ConvertAs<double>(p, in, n, scaled, s, c, out);
  }
}

/** zlib's stream, closed on every path. */
class GzStream
{
public:
  explicit GzStream(const std::string & path)
    : m_File(::gzopen(path.c_str(), "rb"))
  {
    if (m_File)
      ::gzbuffer(m_File, 1 << 18);
  }
  ~GzStream()
  {
    if (m_File)
      ::gzclose(m_File);
  }
  GzStream(const GzStream &) = delete;
  GzStream &
  operator=(const GzStream &) = delete;
  gzFile
  Get() const
  {
    return m_File;
  }
  /** Reads up to `bytes`; returns how many were read, throws on a corrupt stream. */
  uint64_t
  Read(unsigned char * into, uint64_t bytes, const std::string & path)
  {
    uint64_t done = 0;
    while (done < bytes)
    {
      const unsigned chunk = static_cast<unsigned>(std::min<uint64_t>(bytes - done, 1u << 30));
      const int n = ::gzread(m_File, into + done, chunk);
      if (n < 0)
      {
        int error = Z_OK;
        const char * text = ::gzerror(m_File, &error);
        throw UserError(path, std::string("voxel data cannot be read, the file may be truncated or corrupt") +
                                " (" + (text ? text : "zlib") + ")");
      }
      if (n == 0)
        break;
      done += static_cast<uint64_t>(n);
    }
    return done;
  }

private:
  gzFile m_File;
};

[[noreturn]] void
ThrowShort(const std::string & path, uint64_t length, uint64_t expected)
{
  std::ostringstream msg;
  msg << "data is shorter than the header claims (" << length << " of " << expected
      << " bytes; a cut or truncated file?)";
  throw UserError(path, msg.str());
}
} // namespace

VolumeHeader
ReadNiftiHeader(const std::string & path)
{
  NiftiLayout p;
  const VolumeHeader h = ParseNiftiHeader(path, p);
  CheckPlainLength(path, p);
  return h;
}

VolumeType::Pointer
ReadNiftiVolume(const std::string & path, const ReadOptions & options)
{
  NiftiLayout p;
  const VolumeHeader h = ParseNiftiHeader(path, p);
  CheckFrame(h, options.Frame);
  const uint64_t voxels = FrameVoxels(h);
  CheckMemory(h, voxels, options.MemoryLimitBytes);
  // After the memory check: a header claiming too much is refused for that, not for its data.
  CheckPlainLength(path, p);

  auto image = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::SpacingType spacing;
  VolumeType::PointType origin;
  VolumeType::DirectionType direction;
  {
    // The full 3D geometry, also of a 2D image (its third column checked in Parse).
    const double flip[3] = { -1.0, -1.0, 1.0 };
    for (unsigned int k = 0; k < 3; ++k)
    {
      region.SetSize(k, p.Size[k]);
      double sq = 0.0;
      for (int r = 0; r < 3; ++r)
        sq += p.Affine[r][k] * p.Affine[r][k];
      spacing[k] = std::sqrt(sq);
      origin[k] = flip[k] * p.Affine[k][3];
      for (unsigned int r = 0; r < 3; ++r)
        direction(r, k) = flip[r] * p.Affine[r][k] / spacing[k];
    }
  }
  image->SetRegions(region);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();

  const uint64_t frameBytes = voxels * p.TypeBytes;
  const uint64_t expected = TotalBytes(p);
  GzStream in(p.DataPath);
  if (!in.Get())
    throw UserError(path, "its data file '" + p.DataPath + "' cannot be opened");
  const uint64_t start = p.Offset + options.Frame * frameBytes;
  // Skip the header (and earlier frames): a seek in a plain file; a compressed stream is read
  // through (gzseek would do the same), which tells where a cut one ends.
  const bool compressed = IsGzipFile(p.DataPath);
  uint64_t position = 0;
  std::vector<unsigned char> buffer(std::size_t{ 1 } << 22);
  if (!compressed && start < (uint64_t{ 1 } << 62) &&
      ::gzseek(in.Get(), static_cast<z_off_t>(start), SEEK_SET) == static_cast<z_off_t>(start))
  {
    position = start;
  }
  while (position < start)
  {
    const uint64_t n = in.Read(buffer.data(), std::min<uint64_t>(buffer.size(), start - position), path);
    if (n == 0)
      ThrowShort(path, position, expected);
    position += n;
  }
  float * out = image->GetBufferPointer();
  const std::size_t perChunk = buffer.size() / p.TypeBytes;
  std::size_t beyond = 0;
  for (uint64_t done = 0; done < voxels;)
  {
    const std::size_t n = static_cast<std::size_t>(std::min<uint64_t>(perChunk, voxels - done));
    const uint64_t got = in.Read(buffer.data(), uint64_t{ n } * p.TypeBytes, path);
    position += got;
    if (got < uint64_t{ n } * p.TypeBytes)
      ThrowShort(path, position, expected);
    beyond += ConvertVoxels(p, h, buffer.data(), n, out + done);
    done += n;
  }
  // The rest of a compressed file (later frames) must be there too: a cut file is refused as such
  // whichever frame is read (an uncompressed one was checked by its size).
  if (compressed)
  {
    while (position < expected)
    {
      const uint64_t n = in.Read(buffer.data(), std::min<uint64_t>(buffer.size(), expected - position), path);
      if (n == 0)
        ThrowShort(path, position, expected);
      position += n;
    }
  }
  if (beyond > 0)
  {
    throw UserError(path, "holds " + std::to_string(beyond) + " " + p.TypeName +
                            " voxel(s) beyond the range of float (|v| > 3.4e38, after scaling); depvr "
                            "computes in float");
  }
  return image;
}

} // namespace io_detail
} // namespace depvr
