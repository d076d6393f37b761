// DICOM in depvr's process (depvrDicomInternal.h): the files of a directory and their series, and
// reading the voxels. GDCM runs only in child processes (depvrDicomFile.cxx): a file that crashes
// it is refused, or skipped with a warning in a directory. The geometry: depvrDicomGeometry.cxx.
#include "depvrChildProcess.h"
#include "depvrDicomInternal.h"
#include "depvrIOInternal.h"

#include "itkMetaDataObject.h"
#include "itkImportImageContainer.h"
#include "itkObjectFactoryBase.h"
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <dirent.h>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace depvr
{
using io_detail::BaseName;
using io_detail::DicomFileInfo;
using io_detail::DicomPlan;
using io_detail::IsDirectory;

namespace
{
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

/** One warning line per file and reason in a process (ReadVolumeHeader and ReadVolume both scan). */
void
WarnOnce(const std::string & path, const std::string & why)
{
  static std::mutex mutex;
  static std::set<std::string> given;
  std::lock_guard<std::mutex> lock(mutex);
  if (given.insert(path + '\n' + why).second)
  {
    std::cerr << "depvr: warning: " << path << ": " << why << std::endl;
  }
}

/** The DICOM Part 10 files of a directory (regular files, symbolic links followed), by name. */
std::vector<std::string>
DicomFilesIn(const std::string & directory)
{
  if (::access(directory.c_str(), R_OK | X_OK) != 0)
  {
    throw UserError(directory, std::strerror(errno));
  }
  DIR * d = ::opendir(directory.c_str());
  if (!d)
  {
    throw UserError(directory, std::strerror(errno));
  }
  std::vector<std::string> files;
  const std::string prefix = directory.back() == '/' ? directory : directory + "/";
  while (const dirent * e = ::readdir(d))
  {
    const std::string path = prefix + e->d_name;
    struct stat st;
    if (e->d_name[0] != '.' || (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0))
    {
      if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && io_detail::IsDicomFile(path))
      {
        files.push_back(path);
      }
    }
  }
  ::closedir(d);
  std::sort(files.begin(), files.end());
  return files;
}

/** The headers of the files, parsed by GDCM in a child process. A file during which the child
 * ends (an assertion, a crash) gets that as its Problem, and a new child goes on after it. */
std::vector<DicomFileInfo>
ScanFiles(const std::vector<std::string> & paths)
{
  // A header is smaller than its file: more memory than that means a corrupt length field, such as
  // pydicom's SC_rgb_jpeg.dcm (implicit VR under an explicit transfer syntax), on which GDCM spent
  // 10 s filling gigabytes before failing.
  uint64_t largest = 0;
  for (const auto & p : paths)
  {
    struct stat st;
    if (::stat(p.c_str(), &st) == 0)
      largest = std::max<uint64_t>(largest, static_cast<uint64_t>(st.st_size));
  }
  const uint64_t allowance = (uint64_t{ 512 } << 20) + 2 * largest;
  std::vector<DicomFileInfo> scanned;
  while (scanned.size() < paths.size())
  {
    const std::size_t first = scanned.size();
    io_detail::ChildProcess child(
      [&paths, first](io_detail::ChildProcess::Writer & out) {
        for (std::size_t i = first; i < paths.size(); ++i)
        {
          // Invalid UTF-8 (a Latin-1 attribute) must not stop the message: it is replaced.
          out.Send('F', nlohmann::json(io_detail::ParseDicomFile(paths[i]))
                          .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
        }
      },
      allowance);
    char kind = 0;
    uint64_t length = 0;
    std::string text;
    while (scanned.size() < paths.size() && child.ReadHeader(kind, length) &&
           child.ReadPayload(text, length) && kind == 'F')
    {
      DicomFileInfo f;
      try
      {
        f = nlohmann::json::parse(text).get<DicomFileInfo>();
      }
      catch (const nlohmann::json::exception &)
      {
        f.Problem = "its header could not be passed on from GDCM";
      }
      f.Path = paths[scanned.size()];
      if (f.Problem.empty())
        f.Problem = io_detail::TakeFrameGeometry(f);
      scanned.push_back(f);
    }
    if (scanned.size() < paths.size())
    {
      const std::string how = kind == 'X' ? text : child.Wait();
      DicomFileInfo f;
      f.Path = paths[scanned.size()];
      f.Problem = "the DICOM library (GDCM) crashed parsing it (" +
                  (how.empty() ? std::string("it stopped") : how) + "): a corrupt or unusual file";
      scanned.push_back(f);
    }
  }
  return scanned;
}

DicomFileInfo
ScanFile(const std::string & path)
{
  return ScanFiles({ path }).front();
}

/** The image files of a directory by SeriesInstanceUID; files GDCM cannot parse are skipped
 * with a warning (non-image DICOM files, such as a DICOMDIR or a report, silently). */
std::map<std::string, std::vector<DicomFileInfo>>
SeriesIn(const std::string & directory)
{
  std::map<std::string, std::vector<DicomFileInfo>> series;
  for (auto & f : ScanFiles(DicomFilesIn(directory)))
  {
    if (!f.Problem.empty())
      WarnOnce(f.Path, "skipped: " + f.Problem);
    else if (f.Image && f.SeriesUID.empty())
      WarnOnce(f.Path, "skipped: an image without SeriesInstanceUID (0020,000E)");
    else if (f.Image)
      series[f.SeriesUID].push_back(std::move(f));
  }
  return series;
}

/** The series of a directory that `wanted` names (its SeriesInstanceUID, or an identifier
 * depvr 0.1 listed: the UID followed by GDCM's details), or the only one. */
std::string
ChooseSeries(const std::string & directory, const std::map<std::string, std::vector<DicomFileInfo>> & series,
             const std::string & wanted)
{
  std::vector<std::string> uids;
  for (const auto & s : series)
    uids.push_back(s.first);
  if (uids.empty())
  {
    throw UserError(directory,
                    "is a directory without a DICOM series (give a file, or a directory of DICOM slices)");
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
  std::string best;
  for (const auto & u : uids)
  {
    if (u == wanted)
      return u;
    if (wanted.compare(0, u.size() + 1, u + ".") == 0 && u.size() > best.size())
      best = u;
  }
  if (!best.empty())
    return best;
  throw UserError(directory, "no DICOM series '" + wanted + "' (series found: " + JoinList(uids) + ")");
}

DicomPlan
Plan(const std::string & path, const ReadOptions & options)
{
  if (!IsDirectory(path))
  {
    io_detail::CheckReadableFile(path);
    return io_detail::PlanDicomFile(path, ScanFile(path));
  }
  const auto series = SeriesIn(path);
  const std::string uid = ChooseSeries(path, series, options.Series);
  const auto & files = series.at(uid);
  // One file of a series in a folder: as that file alone (a multi-frame image, or one slice).
  return files.size() == 1 ? io_detail::PlanDicomFile(path, files.front())
                           : io_detail::PlanDicomSeries(path, uid, files);
}

/** \class SharedFloats
 * \brief An image buffer in memory shared with the child processes forked after it (mmap
 * MAP_SHARED | MAP_ANONYMOUS): the decoding child writes the voxels, depvr's image keeps them. */
class SharedFloats : public itk::ImportImageContainer<itk::SizeValueType, float>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SharedFloats);
  using Self = SharedFloats;
  using Superclass = itk::ImportImageContainer<itk::SizeValueType, float>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(SharedFloats, ImportImageContainer);

  /** Maps n floats (zeros); throws std::bad_alloc when the system has no room. */
  void
  Map(uint64_t n)
  {
    void * p = ::mmap(nullptr, n * sizeof(float), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED)
      throw std::bad_alloc();
    m_Mapping = p;
    m_Bytes = n * sizeof(float);
    this->SetImportPointer(static_cast<float *>(p), n, false); // the container must not free() it
  }

protected:
  SharedFloats() = default;
  ~SharedFloats() override
  {
    if (m_Mapping)
      ::munmap(m_Mapping, m_Bytes);
  }

private:
  void * m_Mapping{ nullptr };
  std::size_t m_Bytes{ 0 };
};
} // namespace

namespace io_detail
{
bool
IsDicomInput(const std::string & path)
{
  return !path.empty() && (IsDirectory(path) || IsDicomFile(path));
}

VolumeHeader
ReadDicomHeader(const std::string & path, const ReadOptions & options)
{
  return Plan(path, options).Header;
}

VolumeType::Pointer
ReadDicomVolume(const std::string & path, const ReadOptions & options)
{
  const DicomPlan plan = Plan(path, options);
  const VolumeHeader & h = plan.Header;
  if (h.Components != 1)
  {
    throw UserError(path,
                    "has " + std::to_string(h.Components) + " components per voxel, expected a scalar image");
  }
  CheckFrame(h, options.Frame);
  CheckMemory(h, FrameVoxels(h), options.MemoryLimitBytes);

  // The child decodes straight into memory shared with this process, which becomes the image's
  // buffer: no copy through a pipe (a 512 x 512 x 300 CT: 300 MB of floats).
  const uint64_t voxels = FrameVoxels(h);
  SharedFloats::Pointer shared = SharedFloats::New();
  shared->Map(voxels);
  const std::vector<DicomFileInfo> & files = plan.Files;
  // GDCM holds a whole file and its decoded pixels (a JPEG 2000 decoder, 4 bytes a pixel more),
  // depvr a copy of them.
  uint64_t largest = 0;
  uint64_t largestFile = 0;
  for (const auto & f : files)
  {
    struct stat st;
    const uint64_t bytes = ::stat(f.Path.c_str(), &st) == 0 ? static_cast<uint64_t>(st.st_size) : 0;
    largest = std::max(largest, 4 * bytes + 16 * uint64_t{ f.Rows } * f.Columns * f.Frames);
    largestFile = std::max(largestFile, bytes + 4 * uint64_t{ f.Rows } * f.Columns * f.Frames);
  }
  // One message per file: the idle limit grows with the largest file (a minute, and a minute more
  // per 100 MB of its bytes and decoded values: a JPEG 2000 multi-frame file of a gigabyte on a
  // busy host may take minutes, a hang on a crafted small file is still stopped after one).
  const double idleSeconds =
    ChildProcess::kDefaultIdleSeconds * (1.0 + static_cast<double>(largestFile) / (100.0 * (1 << 20)));
  float * const buffer = shared->GetBufferPointer();
  ChildProcess child(
    [&files, buffer](ChildProcess::Writer & out) {
      float * values = buffer;
      for (const auto & f : files)
      {
        try
        {
          DecodeDicomFile(f, values);
        }
        catch (const std::exception & e)
        {
          out.Send('E', e.what());
          return;
        }
        values += uint64_t{ f.Rows } * f.Columns * f.Frames;
        out.Send('D', "");
      }
    },
    (uint64_t{ 1 } << 30) + largest, idleSeconds);
  const bool series = IsDirectory(path) && files.size() > 1;
  auto refuse = [&](const DicomFileInfo & f, const std::string & why) {
    return series ? UserError(path, "DICOM series " + h.SeriesUID + ": " + BaseName(f.Path) + ": " + why)
                  : UserError(path, why);
  };
  for (const auto & f : files)
  {
    char kind = 0;
    uint64_t length = 0;
    std::string text;
    if (!child.ReadHeader(kind, length) || !child.ReadPayload(text, length))
      throw refuse(f, "the DICOM library (GDCM) crashed decoding its pixel data (" + child.Wait() + ")");
    if (kind != 'D')
      throw refuse(f, kind == 'E' ? text : "its pixel data cannot be decoded (" + text + ")");
  }
  (void)child.Wait(); // every file came: how the child ended does not matter

  auto image = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::SpacingType spacing;
  VolumeType::PointType origin;
  VolumeType::DirectionType direction;
  for (unsigned int d = 0; d < 3; ++d)
  {
    region.SetSize(d, h.Size[d]);
    spacing[d] = h.Spacing[d];
    origin[d] = h.Origin[d];
    for (unsigned int c = 0; c < 3; ++c)
      direction(d, c) = h.Direction[d][c];
  }
  image->SetRegions(region);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->SetPixelContainer(shared);
  // The keys of ITK's GDCMImageIO, so that a consumer of its dictionary finds them where it would.
  itk::EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), "0028|0004", h.Photometric);
  itk::EncapsulateMetaData<std::string>(image->GetMetaDataDictionary(), "0020|000e", h.SeriesUID);
  return image;
}

void
RemoveGDCMFromImageIOFactory()
{
  static std::once_flag once;
  std::call_once(once, [] {
    for (itk::ObjectFactoryBase * f : itk::ObjectFactoryBase::GetRegisteredFactories())
    {
      if (std::string(f->GetNameOfClass()) == "GDCMImageIOFactory")
      {
        itk::ObjectFactoryBase::UnRegisterFactory(f);
      }
    }
  });
}
} // namespace io_detail

std::vector<std::string>
ListDicomSeries(const std::string & directory)
{
  std::vector<std::string> uids;
  for (const auto & s : SeriesIn(directory))
    uids.push_back(s.first);
  return uids;
}

} // namespace depvr
