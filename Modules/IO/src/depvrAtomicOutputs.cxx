// AtomicOutputs: every output written to a temporary beside its destination, all renamed only
// when every write succeeded (depvrVolumeIO.h).
#include "depvrVolumeIO.h"
#include "depvrIOInternal.h"

#include "itkImageFileWriter.h"
#include "itkTransformFileWriter.h"
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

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
