#include "depvrVolumeIO.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"
#include "itkTransformFactoryBase.h"
#include "itkTransformFileReader.h"
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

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
 * raw header and the (decompressed) length are checked here. */
void
CheckNiftiFile(const std::string & path)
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
    return; // not NIfTI-1 (e.g. NIfTI-2): ITK's own checks apply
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
  if (ndim < 1 || ndim > 7 || bitpix <= 0 || !(expected >= 0.0))
  {
    ::gzclose(f);
    return; // ITK refuses these with its own message
  }
  expected += voxels * bitpix / 8.0;
  double length = static_cast<double>(sizeof h);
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

/** MetaIO reads uncompressed data shorter than the header claims without complaint (the rest
 * is left as it was): the data's length is checked against the header's size here. */
void
CheckMetaImageFile(const std::string & path, uint64_t expectedBytes)
{
  FILE * f = std::fopen(path.c_str(), "rb");
  if (!f)
  {
    throw UserError(path, "cannot be opened");
  }
  std::string header;
  char line[4096];
  bool compressed = false;
  std::string dataFile;
  while (std::fgets(line, sizeof line, f))
  {
    header += line;
    std::string l = Lower(line);
    const auto eq = l.find('=');
    if (eq == std::string::npos)
      continue;
    std::string key = l.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    std::string value = std::string(line).substr(eq + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r\n") + 1);
    if (key == "compresseddata" && Lower(value) == "true")
      compressed = true;
    if (key == "elementdatafile")
    {
      dataFile = value;
      break;
    }
  }
  std::fclose(f);
  if (compressed || dataFile.empty())
  {
    return;
  }
  struct stat st;
  uint64_t available = 0;
  if (Lower(dataFile) == "local")
  {
    if (::stat(path.c_str(), &st) != 0)
      return;
    available = static_cast<uint64_t>(st.st_size) - std::min<uint64_t>(st.st_size, header.size());
  }
  else
  {
    if (dataFile.find(' ') != std::string::npos || Lower(dataFile) == "list")
      return; // file lists and patterns: ITK's checks apply
    const std::string data = dataFile[0] == '/' ? dataFile : DirectoryOf(path) + "/" + dataFile;
    if (::stat(data.c_str(), &st) != 0)
      throw UserError(path, "data file '" + dataFile + "' cannot be read (" + std::strerror(errno) + ")");
    available = static_cast<uint64_t>(st.st_size);
  }
  if (available < expectedBytes)
  {
    throw UserError(path, "data is shorter than the header claims (" + std::to_string(available) + " of " +
                            std::to_string(expectedBytes) + " bytes)");
  }
}

VolumeHeader
ReadVolumeHeader(const std::string & path)
{
  CheckReadableFile(path);
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    throw UserError(path, "not an image format depvr reads (NIfTI, NRRD, MetaImage)");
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
  VolumeHeader h;
  h.Path = path;
  h.Dimensions = io->GetNumberOfDimensions();
  h.Components = io->GetNumberOfComponents();
  h.PixelType = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  try
  {
    h.ComponentBytes = static_cast<unsigned int>(io->GetComponentSize()) * h.Components;
  }
  catch (const itk::ExceptionObject &) // ITK throws for an unknown component type
  {
    throw UserError(path, "has an unknown or unsupported voxel type");
  }
  if (h.Dimensions < 2 || h.Dimensions > 4)
  {
    throw UserError(path, "has " + std::to_string(h.Dimensions) + " dimensions, expected 3 (or 2, or 4)");
  }
  for (unsigned int d = 0; d < h.Dimensions; ++d)
  {
    h.Size.push_back(io->GetDimensions(d));
    h.Spacing.push_back(io->GetSpacing(d));
    h.Origin.push_back(io->GetOrigin(d));
    h.Direction.push_back(io->GetDirection(d)); // column d as stored by ITK
    if (h.Size.back() == 0)
    {
      throw UserError(path, "has an empty dimension (size 0 along axis " + std::to_string(d) + ")");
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
  // ITK's GetDirection(d) is column d; transpose into rows.
  std::vector<std::vector<double>> rows(h.Dimensions, std::vector<double>(h.Dimensions, 0.0));
  for (unsigned int c = 0; c < h.Dimensions; ++c)
  {
    for (unsigned int r = 0; r < h.Dimensions && r < h.Direction[c].size(); ++r)
    {
      rows[r][c] = h.Direction[c][r];
    }
  }
  h.Direction = rows;
  if (h.Dimensions >= 3)
  {
    const auto & m = h.Direction;
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (!std::isfinite(det) || std::abs(det) < 1e-6)
    {
      throw UserError(path, "direction matrix is singular or not finite");
    }
  }
  return h;
}

VolumeType::Pointer
ReadVolume(const std::string & path, uint64_t memoryLimitBytes)
{
  const VolumeHeader h = ReadVolumeHeader(path);
  if (h.Components != 1)
  {
    throw UserError(path, "has " + std::to_string(h.Components) + " components per voxel, expected a scalar image");
  }
  uint64_t voxels = 1;
  for (unsigned int d = 0; d < std::min(3u, h.Dimensions); ++d)
  {
    if (h.Size[d] > (uint64_t{ 1 } << 40) / voxels)
    {
      throw UserError(path, "dimensions are absurdly large");
    }
    voxels *= h.Size[d];
  }
  const uint64_t bytes = voxels * sizeof(float);
  if (bytes > memoryLimitBytes)
  {
    std::ostringstream msg;
    msg << "needs " << (bytes >> 20) << " MiB as float, above the memory limit of " << (memoryLimitBytes >> 20)
        << " MiB";
    throw UserError(path, msg.str());
  }
  const std::string lower = Lower(path);
  if (EndsWith(lower, ".nii") || EndsWith(lower, ".nii.gz"))
  {
    CheckNiftiFile(path);
  }
  if (EndsWith(lower, ".mha") || EndsWith(lower, ".mhd"))
  {
    uint64_t all = 1;
    for (uint64_t n : h.Size)
      all *= n;
    CheckMetaImageFile(path, all * h.ComponentBytes);
  }
  auto reader = itk::ImageFileReader<VolumeType>::New();
  reader->SetFileName(path);
  try
  {
    QuietStderr quiet;
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, Describe(e));
  }
  VolumeType::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  return image;
}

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
  const auto * t = dynamic_cast<const AffineTransformType *>(list->front().GetPointer());
  if (!t)
  {
    throw UserError(path, std::string("transform ") + list->front()->GetNameOfClass() +
                            " is not linear (rigid, similarity or affine)");
  }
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
  return EndsWith(p, ".nrrd") || EndsWith(p, ".mha") || EndsWith(p, ".mhd") || EndsWith(p, ".nii") ||
         EndsWith(p, ".nii.gz");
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
