// AtomicOutputs: every output written to a temporary beside its destination, all renamed only
// when every write succeeded (depvrVolumeIO.h).
#include "depvrVolumeIO.h"
#include "depvrIOInternal.h"

#include "itkImageFileWriter.h"
#include "itkTransformFileWriter.h"
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>
#include <zlib.h>

namespace depvr
{
using io_detail::BaseName;
using io_detail::Describe;
using io_detail::DirectoryOf;
using io_detail::QuietStderr;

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
AtomicOutputs::WriteFrames(const std::vector<VolumeType::Pointer> & frames, double frameSpacing,
                           const std::string & description, const std::string & path)
{
  if (frames.empty() || !IsNiftiPath(path))
  {
    throw UserError(path, "4D frames are written as NIfTI (.nii or .nii.gz)");
  }
  using FramesType = itk::Image<float, 4>;
  const auto region3 = frames[0]->GetLargestPossibleRegion();
  FramesType::SizeType size;
  FramesType::SpacingType spacing;
  FramesType::PointType origin;
  FramesType::DirectionType direction;
  direction.SetIdentity();
  for (int a = 0; a < 3; ++a)
  {
    size[a] = region3.GetSize(a);
    spacing[a] = frames[0]->GetSpacing()[a];
    origin[a] = frames[0]->GetOrigin()[a];
    for (int b = 0; b < 3; ++b)
      direction(a, b) = frames[0]->GetDirection()(a, b);
  }
  size[3] = frames.size();
  spacing[3] = frameSpacing;
  origin[3] = 0.0;
  auto image = FramesType::New();
  image->SetRegions(FramesType::RegionType(size));
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  const std::size_t n = region3.GetNumberOfPixels();
  for (std::size_t k = 0; k < frames.size(); ++k)
  {
    if (frames[k]->GetLargestPossibleRegion().GetSize() != region3.GetSize())
    {
      throw UserError(path, "the frames differ in size");
    }
    std::copy(frames[k]->GetBufferPointer(), frames[k]->GetBufferPointer() + n, image->GetBufferPointer() + k * n);
  }
  this->WriteImage(image.GetPointer(), path);

  // ITK 5.2's writer leaves descrip empty and the time unit unset: both are patched into the
  // header of the file just written (gzip reads plain files as they are, so one path for both).
  const std::string temporary = m_Pending.back().first;
  std::string bytes;
  {
    gzFile in = ::gzopen(temporary.c_str(), "rb");
    if (!in)
      throw UserError(path, "cannot be read back");
    char chunk[1 << 16];
    int got;
    while ((got = ::gzread(in, chunk, sizeof(chunk))) > 0)
      bytes.append(chunk, static_cast<std::size_t>(got));
    ::gzclose(in);
  }
  if (bytes.size() < 348)
    throw UserError(path, "was written short");
  bytes[123] = static_cast<char>(2 | 8); // xyzt_units: NIFTI_UNITS_MM | NIFTI_UNITS_SEC
  const std::string text = description.substr(0, 79);
  std::fill(bytes.begin() + 148, bytes.begin() + 228, '\0');
  std::copy(text.begin(), text.end(), bytes.begin() + 148);
  const bool compressed = path.size() > 3 && (path.compare(path.size() - 3, 3, ".gz") == 0 ||
                                              path.compare(path.size() - 3, 3, ".GZ") == 0);
  bool ok = false;
  if (compressed)
  {
    gzFile out = ::gzopen(temporary.c_str(), "wb6");
    if (out)
    {
      ok = true;
      for (std::size_t at = 0; ok && at < bytes.size(); at += std::size_t{ 1 } << 30) // gzwrite counts in int
      {
        const auto part = static_cast<unsigned int>(std::min(bytes.size() - at, std::size_t{ 1 } << 30));
        ok = ::gzwrite(out, bytes.data() + at, part) == static_cast<int>(part);
      }
      ok = (::gzclose(out) == Z_OK) && ok;
    }
  }
  else
  {
    FILE * out = std::fopen(temporary.c_str(), "wb");
    if (out)
    {
      ok = std::fwrite(bytes.data(), 1, bytes.size(), out) == bytes.size();
      ok = (std::fclose(out) == 0) && ok;
    }
  }
  if (!ok)
    throw UserError(path, "cannot be written (disk full?)");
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
  // All or nothing: a destination that exists is first kept under a hard link beside it, so that
  // if a later rename fails (a directory put in the way, a full or read-only file system) every
  // destination renamed before it can be put back as it was. Where the file system has no hard
  // links the renames still happen, only without that undo.
  struct Step
  {
    std::string Backup; // empty: the destination did not exist, or could not be linked
    bool Existed = false;
    bool Renamed = false;
  };
  std::vector<Step> steps(m_Pending.size());
  for (std::size_t k = 0; k < m_Pending.size(); ++k)
  {
    const std::string & destination = m_Pending[k].second;
    if (::access(destination.c_str(), F_OK) == 0)
    {
      steps[k].Existed = true;
      const std::string backup = m_Pending[k].first + ".previous";
      if (::link(destination.c_str(), backup.c_str()) == 0)
      {
        steps[k].Backup = backup;
      }
    }
  }
  auto removeBackups = [&]() {
    for (const auto & step : steps)
    {
      if (!step.Backup.empty())
      {
        std::remove(step.Backup.c_str());
      }
    }
  };
  for (std::size_t k = 0; k < m_Pending.size(); ++k)
  {
    if (std::rename(m_Pending[k].first.c_str(), m_Pending[k].second.c_str()) == 0)
    {
      steps[k].Renamed = true;
      continue;
    }
    const int why = errno;
    for (std::size_t j = 0; j < k; ++j) // undo, newest first does not matter: distinct paths
    {
      const std::string & destination = m_Pending[j].second;
      if (!steps[j].Backup.empty())
      {
        std::rename(steps[j].Backup.c_str(), destination.c_str());
        steps[j].Backup.clear();
      }
      else if (!steps[j].Existed)
      {
        std::remove(destination.c_str());
      }
    }
    removeBackups();
    // The destructor removes the temporaries not renamed; those renamed are gone already.
    std::vector<std::pair<std::string, std::string>> left;
    for (std::size_t j = k; j < m_Pending.size(); ++j)
    {
      left.push_back(m_Pending[j]);
    }
    m_Pending.swap(left);
    throw UserError(m_Pending.front().second, std::string("cannot be written (") + std::strerror(why) + ")");
  }
  removeBackups();
  m_Pending.clear();
}

} // namespace depvr
