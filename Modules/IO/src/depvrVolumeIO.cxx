// Reading volumes: ReadVolumeHeader and ReadVolume of a file (NRRD, MetaImage through ITK; NIfTI
// and Analyze through depvrNiftiReader.cxx) or of DICOM (a file or a directory:
// depvrDicomSeries.cxx), with the checks of geometry, frame and memory before the voxels are read.
// The rest of depvrVolumeIO.h: depvrTransformIO.cxx, depvrOutputPaths.cxx and
// depvrAtomicOutputs.cxx; the file-format checks are in depvrFormatChecks.cxx.
#include "depvrVolumeIO.h"
#include "depvrIOInternal.h"

#include "itkExtractImageFilter.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include <algorithm>
#include <cmath>
#include <sstream>

namespace depvr
{
using io_detail::CheckDataLength;
using io_detail::CheckFrame;
using io_detail::CheckGeometry;
using io_detail::CheckMemory;
using io_detail::CheckMetaImageHeaderText;
using io_detail::CheckReadableFile;
using io_detail::Describe;
using io_detail::FrameVoxels;
using io_detail::IsDicomInput;
using io_detail::IsNiftiFamilyFile;
using io_detail::Lower;
using io_detail::QuietStderr;
using io_detail::ReadDicomHeader;
using io_detail::ReadDicomVolume;
using io_detail::ReadNiftiHeader;
using io_detail::ReadNiftiVolume;

namespace io_detail
{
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
} // namespace io_detail

namespace
{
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

itk::ImageIOBase::Pointer
OpenFile(const std::string & path, VolumeHeader & h)
{
  CheckReadableFile(path);
  CheckMetaImageHeaderText(path);
  io_detail::RemoveGDCMFromImageIOFactory(); // DICOM is read in a child process (depvrDicomSeries.cxx)
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  // Only the formats depvr documents: ITK's factory also offers its PNG, JPEG, BMP and TIFF
  // readers (linked for writing pictures), and libpng aborts the process on a corrupt header.
  // ITK's NIfTI reader neither: a file it takes for NIfTI that depvr's own reader does not serve
  // (IsNiftiFamilyFile) is no NIfTI file.
  const std::string format = io ? FormatName(io) : std::string();
  if (format != "NRRD" && format != "MetaImage" && format != "DICOM")
  {
    throw UserError(path, "not an image format depvr reads (NIfTI, Analyze, NRRD, MetaImage, or a DICOM directory)");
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

/** Doubles beyond float's range became +-Inf in the float volume, and infinite voxels are
 * empty: a float64 volume of 1e300s rendered black without a word. The file's own
 * infinities stay (documented as empty), so only when infinities appear is the file read
 * again as double to tell the two apart (a 4D file cannot be, and says so). */
void
CheckFloat64Range(const std::string & path, const VolumeHeader & h, const VolumeType * image)
{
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

VolumeHeader
ReadVolumeHeader(const std::string & path, const ReadOptions & options)
{
  if (IsDicomInput(path)) // a directory, or a file with 'DICM' at byte 128
  {
    return ReadDicomHeader(path, options);
  }
  if (IsNiftiFamilyFile(path))
  {
    return ReadNiftiHeader(path);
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
  if (IsDicomInput(path))
  {
    return ReadDicomVolume(path, options);
  }
  if (IsNiftiFamilyFile(path))
  {
    return ReadNiftiVolume(path, options);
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
  VolumeType::Pointer image;
  try
  {
    if (h.Dimensions == 4)
    {
      image = ReadFrameOf4D(path, options.Frame);
    }
    else
    {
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
    throw UserError(path, "voxel data cannot be read, the file may be truncated or corrupt (" + Describe(e) + ")");
  }
  if (io->GetComponentType() == itk::IOComponentEnum::DOUBLE)
  {
    CheckFloat64Range(path, h, image);
  }
  return image;
}

} // namespace depvr
