#include "depvrVolumeIO.h"

#include "itkExtractImageFilter.h"
#include "itkGDCMImageIO.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImageFileReader.h"
#include "itkImageSeriesReader.h"
#include "itkMetaDataObject.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkAffineTransform.h"
#include "itkTransformFactoryBase.h"
#include "itkEuler3DTransform.h"
#include "itkIdentityTransform.h"
#include "itkTranslationTransform.h"
#include "itkTransformFileReader.h"
#include "itkTransformFileWriter.h"
#include <algorithm>
#include <fcntl.h>
#include <iomanip>
#include <zlib.h>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <future>
#include <sstream>
#include <system_error>
#include <sys/stat.h>
#include <unistd.h>

namespace depvr
{
namespace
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

/** The first line of an ITK exception, without file and line noise. */
std::string
Describe(const itk::ExceptionObject & e)
{
  std::string d = e.GetDescription();
  const auto nl = d.find('\n');
  if (nl != std::string::npos)
  {
    d = d.substr(0, nl);
  }
  while (!d.empty() && (d.back() == ' ' || d.back() == '.'))
  {
    d.pop_back();
  }
  return d.empty() ? "cannot be read" : d;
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
} // namespace

namespace
{
bool
IsDirectory(const std::string & path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

/** DICOM series in a directory: identifiers and their files. */
itk::GDCMSeriesFileNames::Pointer
DiscoverSeries(const std::string & directory)
{
  if (::access(directory.c_str(), R_OK | X_OK) != 0)
  {
    throw UserError(directory, std::strerror(errno));
  }
  auto names = itk::GDCMSeriesFileNames::New();
  // Series details split one SeriesInstanceUID into groups of equal orientation and size, so
  // that a series is always one regular volume.
  names->SetUseSeriesDetails(true);
  names->SetGlobalWarningDisplay(false);
  try
  {
    names->SetDirectory(directory);
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(directory, Describe(e));
  }
  return names;
}

std::string
JoinList(const std::vector<std::string> & items)
{
  std::string all;
  for (const auto & i : items)
  {
    all += (all.empty() ? "" : ", ") + i;
  }
  return all;
}

/** The series of a directory that options.Series names (exactly, or as the SeriesInstanceUID
 * before GDCM's detail suffix), or the only one. */
std::string
ChooseSeries(const std::string & directory, const itk::GDCMSeriesFileNames::Pointer & names,
             const std::string & wanted)
{
  const std::vector<std::string> uids = names->GetSeriesUIDs();
  if (uids.empty())
  {
    throw UserError(directory, "is a directory without a DICOM series (give a file, or a directory of DICOM slices)");
  }
  if (wanted.empty())
  {
    if (uids.size() > 1)
    {
      throw UserError(directory, "holds " + std::to_string(uids.size()) +
                                   " DICOM series, choose one with --series (or --reference-series/"
                                   "--dependent-series): " +
                                   JoinList(uids));
    }
    return uids.front();
  }
  std::vector<std::string> matches;
  for (const auto & u : uids)
  {
    if (u == wanted)
    {
      return u;
    }
    if (u.compare(0, wanted.size() + 1, wanted + ".") == 0)
    {
      matches.push_back(u);
    }
  }
  if (matches.size() == 1)
  {
    return matches.front();
  }
  throw UserError(directory, "no single DICOM series '" + wanted + "' (series found: " + JoinList(uids) + ")");
}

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

void
CheckGeometry(VolumeHeader & h)
{
  const std::string & path = h.Path;
  for (unsigned int d = 0; d < h.Dimensions; ++d)
  {
    if (h.Size[d] == 0)
    {
      throw UserError(path, "is empty (size 0 along axis " + std::to_string(d) + ")");
    }
  }
  for (unsigned int d = 0; d < std::min(3u, h.Dimensions); ++d)
  {
    if (!std::isfinite(h.Spacing[d]) || !(h.Spacing[d] > 0.0))
    {
      std::ostringstream msg;
      msg << "spacing " << h.Spacing[d] << " along axis " << d << " is not a positive number";
      throw UserError(path, msg.str());
    }
    if (!std::isfinite(h.Origin[d]))
    {
      throw UserError(path, "origin is not finite");
    }
  }
  if (h.Dimensions >= 3)
  {
    const auto & m = h.Direction;
    for (unsigned int r = 0; r < 3; ++r)
    {
      for (unsigned int c = 0; c < 3; ++c)
      {
        if (!std::isfinite(m[r][c]))
        {
          throw UserError(path, "direction matrix is singular or not finite");
        }
      }
    }
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!std::isfinite(det) || std::abs(det) < 1e-6)
    {
      throw UserError(path, "direction matrix is singular or not finite");
    }
    // Direction cosines: columns of unit length, mutually orthogonal (a shear or a scale here
    // would make "spacing" meaningless). The tolerance admits float-precision headers.
    constexpr double kOrthonormalTolerance = 1e-3;
    for (unsigned int a = 0; a < 3; ++a)
    {
      for (unsigned int b = a; b < 3; ++b)
      {
        double dot = 0.0;
        for (unsigned int r = 0; r < 3; ++r)
        {
          dot += m[r][a] * m[r][b];
        }
        if (std::abs(dot - (a == b ? 1.0 : 0.0)) > kOrthonormalTolerance)
        {
          throw UserError(path, "direction matrix is not orthonormal (its columns must be perpendicular unit vectors)");
        }
      }
    }
  }
}

/** Voxels of the 3D frame that will be read. */
uint64_t
FrameVoxels(const VolumeHeader & h)
{
  uint64_t voxels = 1;
  for (unsigned int d = 0; d < std::min(3u, h.Dimensions); ++d)
  {
    if (h.Size[d] > (uint64_t{ 1 } << 40) / voxels)
    {
      throw UserError(h.Path, "dimensions are absurdly large");
    }
    voxels *= h.Size[d];
  }
  return voxels;
}

void
CheckMemory(const VolumeHeader & h, uint64_t voxels, uint64_t limit)
{
  const uint64_t bytes = voxels * sizeof(float);
  if (bytes > limit)
  {
    std::ostringstream msg;
    msg << "needs " << (bytes >> 20) << " MiB as float, above the memory limit of " << (limit >> 20)
        << " MiB (--memory-limit)";
    throw UserError(h.Path, msg.str());
  }
}

VolumeHeader
ReadDicomHeader(const std::string & directory, const ReadOptions & options, std::vector<std::string> & files)
{
  auto names = DiscoverSeries(directory);
  const std::string uid = ChooseSeries(directory, names, options.Series);
  files = names->GetFileNames(uid);
  if (files.empty())
  {
    throw UserError(directory, "DICOM series " + uid + " has no files");
  }
  auto io = itk::GDCMImageIO::New();
  auto reader = itk::ImageSeriesReader<VolumeType>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(files);
  try
  {
    reader->UpdateOutputInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(directory, "DICOM series " + uid + ": " + Describe(e));
  }
  const VolumeType * out = reader->GetOutput();
  VolumeHeader h;
  h.Path = directory;
  h.Format = "DICOM";
  h.SeriesUID = uid;
  h.DicomFiles = static_cast<unsigned int>(files.size());
  h.Dimensions = 3;
  h.Components = io->GetNumberOfComponents();
  h.PixelType = itk::ImageIOBase::GetComponentTypeAsString(io->GetInternalComponentType());
  const auto size = out->GetLargestPossibleRegion().GetSize();
  for (unsigned int d = 0; d < 3; ++d)
  {
    h.Size.push_back(size[d]);
    h.Spacing.push_back(out->GetSpacing()[d]);
    h.Origin.push_back(out->GetOrigin()[d]);
    std::vector<double> row;
    for (unsigned int c = 0; c < 3; ++c)
    {
      row.push_back(out->GetDirection()(d, c));
    }
    h.Direction.push_back(row);
  }
  CheckGeometry(h);
  return h;
}

std::string
FormatName(const itk::ImageIOBase * io)
{
  std::string n = io->GetNameOfClass();
  if (n.find("Nifti") != std::string::npos)
    return "NIfTI";
  if (n.find("NRRD") != std::string::npos || n.find("Nrrd") != std::string::npos)
    return "NRRD";
  if (n.find("Meta") != std::string::npos)
    return "MetaImage";
  if (n.find("GDCM") != std::string::npos)
    return "DICOM";
  const auto io_ = n.find("ImageIO");
  return io_ == std::string::npos ? n : n.substr(0, io_);
}

/** Silences stderr (fd 2) for its lifetime: ITK's NIfTI and MetaIO libraries print their own
 * diagnostics there, and the contract allows exactly one error line (DESIGN.md 3). */
class QuietStderr
{
public:
  QuietStderr()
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
  ~QuietStderr()
  {
    std::fflush(stderr);
    if (m_Saved >= 0)
    {
      ::dup2(m_Saved, STDERR_FILENO);
      ::close(m_Saved);
    }
  }
  QuietStderr(const QuietStderr &) = delete;
  QuietStderr &
  operator=(const QuietStderr &) = delete;

private:
  int m_Saved{ -1 };
};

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

itk::ImageIOBase::Pointer
OpenFile(const std::string & path, VolumeHeader & h)
{
  CheckReadableFile(path);
  CheckMetaImageHeaderText(path);
  if (IsNiftiPath(path))
  {
    CheckNiftiHeader(path); // before ITK reads the header: its orientation can abort the process
  }
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  // Only the formats depvr documents: ITK's factory also offers its PNG, JPEG, BMP and TIFF
  // readers (linked for writing pictures), and libpng aborts the process on a corrupt header.
  const std::string format = io ? FormatName(io) : std::string();
  if (format != "NIfTI" && format != "NRRD" && format != "MetaImage" && format != "DICOM")
  {
    throw UserError(path, "not an image format depvr reads (NIfTI, NRRD, MetaImage, or a DICOM directory)");
  }
  io->SetFileName(path);
  try
  {
    QuietStderr quiet;
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, Describe(e));
  }
  try
  {
    (void)io->GetComponentSize();
  }
  catch (const itk::ExceptionObject &) // ITK throws for an unknown component type
  {
    throw UserError(path, "has an unknown or unsupported voxel type");
  }
  h.Path = path;
  h.Format = format;
  h.Dimensions = io->GetNumberOfDimensions();
  h.Components = io->GetNumberOfComponents();
  h.PixelType = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  if (h.Dimensions < 2 || h.Dimensions > 4)
  {
    throw UserError(path, "has " + std::to_string(h.Dimensions) + " dimensions, expected 3 (or 2, or 4)");
  }
  for (unsigned int d = 0; d < h.Dimensions; ++d)
  {
    h.Size.push_back(io->GetDimensions(d));
    h.Spacing.push_back(io->GetSpacing(d));
    h.Origin.push_back(io->GetOrigin(d));
  }
  // ITK's GetDirection(d) is column d; store rows.
  h.Direction.assign(h.Dimensions, std::vector<double>(h.Dimensions, 0.0));
  for (unsigned int c = 0; c < h.Dimensions; ++c)
  {
    const std::vector<double> column = io->GetDirection(c);
    for (unsigned int r = 0; r < h.Dimensions && r < column.size(); ++r)
    {
      h.Direction[r][c] = column[r];
    }
  }
  h.Frames = h.Dimensions == 4 ? h.Size[3] : 1;
  CheckGeometry(h);
  return io;
}

void
CheckFrame(const VolumeHeader & h, uint64_t frame)
{
  if (frame >= h.Frames)
  {
    throw UserError(h.Path, "frame " + std::to_string(frame) + " is out of range (the image has " +
                              std::to_string(h.Frames) + (h.Frames == 1 ? " frame" : " frames, 0 to " +
                                                                                     std::to_string(h.Frames - 1)) +
                              ")");
  }
}

VolumeType::Pointer
ReadFrameOf4D(const std::string & path, uint64_t frame)
{
  using Volume4DType = itk::Image<float, 4>;
  auto reader = itk::ImageFileReader<Volume4DType>::New();
  reader->SetFileName(path);
  reader->UpdateOutputInformation();
  Volume4DType::RegionType region = reader->GetOutput()->GetLargestPossibleRegion();
  region.SetIndex(3, region.GetIndex(3) + static_cast<itk::IndexValueType>(frame));
  region.SetSize(3, 0); // ExtractImageFilter collapses an axis of size 0
  auto extract = itk::ExtractImageFilter<Volume4DType, VolumeType>::New();
  extract->SetInput(reader->GetOutput());
  extract->SetExtractionRegion(region);
  extract->SetDirectionCollapseToSubmatrix();
  extract->Update();
  VolumeType::Pointer image = extract->GetOutput();
  image->DisconnectPipeline();
  return image;
}
} // namespace

uint64_t
ParseMemorySize(const std::string & text, const std::string & option)
{
  std::size_t used = 0;
  double value = 0.0;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  std::string unit = Lower(text.substr(used));
  if (!unit.empty() && unit.back() == 'b')
  {
    unit.pop_back();
  }
  if (!unit.empty() && unit.back() == 'i')
  {
    unit.pop_back();
  }
  double factor = 0.0;
  if (unit.empty())
    factor = 1.0;
  else if (unit == "k")
    factor = 1024.0;
  else if (unit == "m")
    factor = 1024.0 * 1024.0;
  else if (unit == "g")
    factor = 1024.0 * 1024.0 * 1024.0;
  else if (unit == "t")
    factor = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  const double bytes = value * factor;
  if (used == 0 || factor == 0.0 || !std::isfinite(bytes) || !(bytes >= 1.0) || bytes > 1.8e19)
  {
    throw UserError(option, "'" + text + "' is not a memory size (e.g. 8G, 512M or a number of bytes)");
  }
  return static_cast<uint64_t>(bytes);
}

std::vector<std::string>
ListDicomSeries(const std::string & directory)
{
  return DiscoverSeries(directory)->GetSeriesUIDs();
}

VolumeHeader
ReadVolumeHeader(const std::string & path, const ReadOptions & options)
{
  if (!path.empty() && IsDirectory(path))
  {
    std::vector<std::string> files;
    return ReadDicomHeader(path, options, files);
  }
  VolumeHeader h;
  OpenFile(path, h);
  return h;
}

VolumeType::Pointer
ReadVolume(const std::string & path, uint64_t memoryLimitBytes)
{
  ReadOptions options;
  options.MemoryLimitBytes = memoryLimitBytes;
  return ReadVolume(path, options);
}

VolumeType::Pointer
ReadVolume(const std::string & path, const ReadOptions & options)
{
  if (!path.empty() && IsDirectory(path))
  {
    std::vector<std::string> files;
    const VolumeHeader h = ReadDicomHeader(path, options, files);
    if (h.Components != 1)
    {
      throw UserError(path, "has " + std::to_string(h.Components) + " components per voxel, expected a scalar image");
    }
    CheckFrame(h, options.Frame);
    CheckMemory(h, FrameVoxels(h), options.MemoryLimitBytes);
    auto reader = itk::ImageSeriesReader<VolumeType>::New();
    reader->SetImageIO(itk::GDCMImageIO::New()); // applies rescale slope and intercept
    reader->SetFileNames(files);
    try
    {
      reader->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      throw UserError(path, "DICOM series " + h.SeriesUID + ": " + Describe(e));
    }
    VolumeType::Pointer image = reader->GetOutput();
    image->DisconnectPipeline();
    // ITK spaces the slices evenly whatever their positions, and only records the deviation.
    double deviation = 0.0;
    if (itk::ExposeMetaData<double>(image->GetMetaDataDictionary(), "ITK_non_uniform_sampling_deviation", deviation) &&
        deviation > 1e-3 * image->GetSpacing()[2])
    {
      std::ostringstream msg;
      msg << "DICOM series " << h.SeriesUID << ": slices are not evenly spaced (a missing slice?): positions deviate by up to "
          << deviation << " mm";
      throw UserError(path, msg.str());
    }
    return image;
  }

  VolumeHeader h;
  itk::ImageIOBase::Pointer io = OpenFile(path, h);
  if (h.Components != 1)
  {
    throw UserError(path, "has " + std::to_string(h.Components) + " components per voxel, expected a scalar image");
  }
  CheckFrame(h, options.Frame);
  uint64_t voxels = FrameVoxels(h);
  if (h.Dimensions == 4 && !io->CanStreamRead())
  {
    voxels *= h.Frames; // the whole file is read before the frame is extracted
  }
  CheckMemory(h, voxels, options.MemoryLimitBytes);
  // After the memory check: a header claiming too much is refused for that, not for its data.
  CheckDataLength(path);
  // Truncated .nii.gz streams, which ITK accepts: the check decompresses the whole file, as
  // ITK's read does, so it runs beside the read (a float PET of ch2bet's size: 0.2 s each).
  std::future<void> lengthCheck;
  if (IsNiftiPath(path))
  {
    const double expected = CheckNiftiHeader(path); // pixdim 0 or NaN
    if (expected >= 0.0 && !IsGzip(path))
    {
      CheckNiftiLength(path, expected); // a plain file: no decompression, and ITK never sees it short
    }
    else if (expected >= 0.0)
    {
      try
      {
        lengthCheck = std::async(std::launch::async, [path, expected] { CheckNiftiLength(path, expected); });
      }
      catch (const std::system_error &) // no thread to spare: check first
      {
        CheckNiftiLength(path, expected);
      }
    }
  }
  // The check's verdict comes first, read or not: a short file is reported as short.
  auto checked = [&lengthCheck] {
    if (lengthCheck.valid())
    {
      lengthCheck.get();
    }
  };
  VolumeType::Pointer image;
  try
  {
    if (h.Dimensions == 4)
    {
      image = ReadFrameOf4D(path, options.Frame);
    }
    else
    {
      // ITK's readers apply the file's scaling (NIfTI scl_slope/scl_inter) when the output is float.
      auto reader = itk::ImageFileReader<VolumeType>::New();
      reader->SetFileName(path);
      QuietStderr quiet;
      reader->Update();
      image = reader->GetOutput();
      image->DisconnectPipeline();
    }
  }
  catch (const itk::ExceptionObject & e)
  {
    checked();
    throw UserError(path, "voxel data cannot be read, the file may be truncated or corrupt (" + Describe(e) + ")");
  }
  catch (...)
  {
    if (lengthCheck.valid())
    {
      lengthCheck.wait();
    }
    throw;
  }
  checked();
  if (io->GetComponentType() == itk::IOComponentEnum::DOUBLE)
  {
    // Doubles beyond float's range became +-Inf in the float volume, and infinite voxels are
    // empty: a float64 volume of 1e300s rendered black without a word. The file's own
    // infinities stay (documented as empty), so only when infinities appear is the file read
    // again as double to tell the two apart (a 4D file cannot be, and says so).
    const float * d = image->GetBufferPointer();
    const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
    if (std::any_of(d, d + n, [](float v) { return std::isinf(v); }))
    {
      std::size_t beyond = 0;
      std::string what = " float64 voxel(s) beyond the range of float (|v| > 3.4e38)";
      if (h.Dimensions == 4)
      {
        beyond = static_cast<std::size_t>(std::count_if(d, d + n, [](float v) { return std::isinf(v); }));
        what = " float64 voxel(s) that are infinite or beyond the range of float (|v| > 3.4e38)";
      }
      else
      {
        auto reader = itk::ImageFileReader<itk::Image<double, 3>>::New();
        reader->SetFileName(path);
        QuietStderr quiet;
        reader->Update();
        const double * v = reader->GetOutput()->GetBufferPointer();
        for (std::size_t i = 0; i < n; ++i)
          beyond += std::isfinite(v[i]) && std::isinf(d[i]);
      }
      if (beyond > 0)
        throw UserError(path, "holds " + std::to_string(beyond) + what + "; depvr computes in float");
    }
  }
  return image;
}

namespace
{
/** ITK's text transform reader fills missing parameters with 0, ignores extra ones and stops at
 * the first token it cannot read (nan, inf, junk), so a damaged file moved the dependent without
 * a word. A text file (.tfm, .txt: the extensions ITK reads as text) must have a Parameters line
 * with exactly the transform's number of finite numbers and, where the class has fixed
 * parameters, a FixedParameters line with as many; keys are read as ITK reads them (trimmed,
 * up to the first ':'), and every such line is checked. */
void
CheckTransformParameterText(const std::string & path, const itk::TransformBaseTemplate<double> & t)
{
  const std::string lower = Lower(path);
  if (!EndsWith(lower, ".tfm") && !EndsWith(lower, ".txt"))
  {
    return; // HDF5 or MATLAB: ITK's binary readers check their own counts
  }
  // The counts of a new transform of the class: the one read has the file's.
  const itk::LightObject::Pointer fresh = t.CreateAnother();
  const auto * blank = dynamic_cast<const itk::TransformBaseTemplate<double> *>(fresh.GetPointer());
  if (!blank)
  {
    return;
  }
  const std::size_t expected[2] = { blank->GetNumberOfParameters(), blank->GetFixedParameters().Size() };
  const char * names[2] = { "Parameters", "FixedParameters" };
  // Files of ITK before 4.x have no ComputeZYX flag after an Euler3DTransform's centre.
  const bool euler = dynamic_cast<const itk::Euler3DTransform<double> *>(&t) != nullptr;
  auto trim = [](const std::string & x) {
    const auto first = x.find_first_not_of(" \t\r");
    const auto last = x.find_last_not_of(" \t\r");
    return first == std::string::npos ? std::string() : x.substr(first, last - first + 1);
  };
  std::ifstream in(path);
  std::string line;
  bool seen[2] = { false, false };
  while (std::getline(in, line))
  {
    const auto colon = line.find(':');
    if (colon == std::string::npos)
    {
      continue;
    }
    const std::string key = trim(line.substr(0, colon));
    for (int k = 0; k < 2; ++k)
    {
      if (key != names[k])
      {
        continue;
      }
      seen[k] = true;
      std::istringstream tokens(line.substr(colon + 1));
      std::string token;
      std::size_t count = 0;
      while (tokens >> token)
      {
        char * end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end != token.c_str() + token.size() || !std::isfinite(v))
        {
          throw UserError(path, std::string(names[k]) + ": '" + token + "' is not a finite number");
        }
        ++count;
      }
      const bool ignored = k == 1 && expected[1] == 0; // ITK ignores them (a translation's)
      const bool oldEuler = k == 1 && euler && count == 3;
      if (count != expected[k] && !ignored && !oldEuler)
      {
        throw UserError(path, std::string(names[k]) + ": " + std::to_string(count) + " numbers, " +
                                t.GetNameOfClass() + " has " + std::to_string(expected[k]));
      }
    }
  }
  for (int k = 0; k < 2; ++k)
  {
    if (!seen[k] && expected[k] > 0)
    {
      throw UserError(path, std::string("no ") + names[k] + " line for " + t.GetNameOfClass());
    }
  }
}
} // namespace

AffineTransformType::ConstPointer
ReadAffineTransform(const std::string & path)
{
  CheckReadableFile(path);
  itk::TransformFactoryBase::RegisterDefaultTransforms();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path);
  try
  {
    QuietStderr quiet;
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, "not a readable ITK transform file (" + Describe(e) + ")");
  }
  catch (const std::exception & e) // ITK's parser throws std::out_of_range on some garbage
  {
    throw UserError(path, std::string("not a readable ITK transform file (") + e.what() + ")");
  }
  const auto * list = reader->GetTransformList();
  if (!list || list->empty())
  {
    throw UserError(path, "holds no transform");
  }
  if (list->size() != 1)
  {
    throw UserError(path, "holds " + std::to_string(list->size()) + " transforms, expected one linear transform");
  }
  const itk::TransformBaseTemplate<double> * read = list->front().GetPointer();
  const auto * t = dynamic_cast<const AffineTransformType *>(read);
  if (dynamic_cast<const itk::IdentityTransform<double, 3> *>(read))
  {
    return AffineTransformType::ConstPointer(itk::AffineTransform<double, 3>::New().GetPointer());
  }
  if (const auto * shift = dynamic_cast<const itk::TranslationTransform<double, 3> *>(read))
  {
    CheckTransformParameterText(path, *read);
    // A translation is rigid: the same map as an affine transform with the identity matrix.
    auto affine = itk::AffineTransform<double, 3>::New();
    affine->SetOffset(shift->GetOffset());
    return AffineTransformType::ConstPointer(affine.GetPointer());
  }
  if (!t)
  {
    throw UserError(path, std::string("transform ") + list->front()->GetNameOfClass() +
                            " is not linear (rigid, similarity or affine)");
  }
  CheckTransformParameterText(path, *read);
  const auto m = t->GetMatrix().GetVnlMatrix();
  double det = vnl_determinant(m);
  if (!std::isfinite(det) || std::abs(det) < 1e-9)
  {
    throw UserError(path, "transform matrix is singular");
  }
  return AffineTransformType::ConstPointer(t);
}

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

void
AtomicOutputs::WriteTransform(const itk::TransformBaseTemplate<double> * transform, const std::string & path)
{
  const std::string temporary = this->Reserve(path);
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetFileName(temporary);
  writer->SetInput(transform);
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, "cannot be written (" + Describe(e) + ")");
  }
}

AtomicOutputs::~AtomicOutputs()
{
  for (const auto & p : m_Pending)
  {
    std::remove(p.first.c_str());
  }
}

std::string
AtomicOutputs::Reserve(const std::string & path)
{
  static std::atomic<unsigned int> counter{ 0 };
  // Same directory (rename stays atomic), same extension (ITK picks the format by it).
  const std::string temporary = DirectoryOf(path) + "/.depvr-tmp-" + std::to_string(::getpid()) + "-" +
                                std::to_string(counter++) + "-" + BaseName(path);
  m_Pending.emplace_back(temporary, path);
  return temporary;
}

template <typename TImage>
void
AtomicOutputs::WriteImage(const TImage * image, const std::string & path)
{
  const std::string temporary = this->Reserve(path);
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetFileName(temporary);
  writer->SetInput(image);
  writer->SetUseCompression(true);
  try
  {
    QuietStderr quiet;
    writer->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, "cannot be written (" + Describe(e) + ")");
  }
}

void
AtomicOutputs::Write(const PictureType * image, const std::string & path)
{
  this->WriteImage(image, path);
}
void
AtomicOutputs::Write(const RGBAImageType * image, const std::string & path)
{
  this->WriteImage(image, path);
}
void
AtomicOutputs::Write(const FloatImageType * image, const std::string & path)
{
  this->WriteImage(image, path);
}
void
AtomicOutputs::Write(const PointImageType * image, const std::string & path)
{
  this->WriteImage(image, path);
}
void
AtomicOutputs::Write(const VolumeType * image, const std::string & path)
{
  this->WriteImage(image, path);
}

void
AtomicOutputs::WriteText(const std::string & text, const std::string & path)
{
  const std::string temporary = this->Reserve(path);
  FILE * f = std::fopen(temporary.c_str(), "wb");
  if (!f)
  {
    throw UserError(path, std::string("cannot be written (") + std::strerror(errno) + ")");
  }
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed)
  {
    throw UserError(path, "cannot be written (disk full?)");
  }
}

void
AtomicOutputs::Commit()
{
  for (const auto & p : m_Pending)
  {
    if (std::rename(p.first.c_str(), p.second.c_str()) != 0)
    {
      throw UserError(p.second, std::string("cannot be written (") + std::strerror(errno) + ")");
    }
  }
  m_Pending.clear();
}

} // namespace depvr
