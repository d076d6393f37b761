// DICOM: the series of a directory (GDCM discovery), the one chosen, and reading it
// (depvrIOInternal.h).
#include "depvrIOInternal.h"

#include "itkGDCMImageIO.h"
#include "itkGDCMSeriesFileNames.h"
#include "itkImageSeriesReader.h"
#include "itkMetaDataObject.h"
#include <cerrno>
#include <cstring>
#include <sstream>
#include <unistd.h>

namespace depvr
{
using io_detail::Describe;

namespace
{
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
} // namespace

namespace io_detail
{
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

VolumeType::Pointer
ReadDicomVolume(const std::string & path, const ReadOptions & options)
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
  if (itk::ExposeMetaData<double>(image->GetMetaDataDictionary(), "ITK_non_uniform_sampling_deviation",
                                  deviation) &&
      deviation > 1e-3 * image->GetSpacing()[2])
  {
    std::ostringstream msg;
    msg << "DICOM series " << h.SeriesUID
        << ": slices are not evenly spaced (a missing slice?): positions deviate by up to " << deviation
        << " mm";
    throw UserError(path, msg.str());
  }
  return image;
}
} // namespace io_detail

std::vector<std::string>
ListDicomSeries(const std::string & directory)
{
  return DiscoverSeries(directory)->GetSeriesUIDs();
}

} // namespace depvr
