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
#include <sstream>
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
  auto reader = itk::ImageFileReader<VolumeType>::New();
  reader->SetFileName(path);
  try
  {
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
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw UserError(path, "not a readable ITK transform file (" + Describe(e) + ")");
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
