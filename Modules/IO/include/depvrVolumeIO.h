#ifndef depvrVolumeIO_h
#define depvrVolumeIO_h

#include "depvrError.h"
#include "depvrImageTypes.h"
#include "itkMatrixOffsetTransformBase.h"
#include "itkTransformBase.h"
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace depvr
{
/** Default ceiling on the voxels of one volume read as float: refuses, before allocating,
 * files that would not fit next to the renderer's working set on a 24 GiB machine. */
constexpr uint64_t kDefaultMemoryLimitBytes = uint64_t{ 8 } << 30;

/** What a file's header says, without reading the voxels. */
struct VolumeHeader
{
  std::string Path;
  std::string PixelType;     // component type on disk, e.g. "int16"
  unsigned int Components{ 1 };
  unsigned int ComponentBytes{ 4 }; // bytes of one voxel on disk (all components)
  unsigned int Dimensions{ 3 };
  std::vector<uint64_t> Size; // all dimensions of the file
  std::vector<double> Spacing;
  std::vector<double> Origin;
  std::vector<std::vector<double>> Direction; // rows
  std::string Format;         // "NIfTI-1", "NIfTI-2", "Analyze 7.5", "NRRD", "MetaImage", "DICOM"
  uint64_t Frames{ 1 };       // the 4th dimension's size (1 for 2D and 3D images)
  std::string SeriesUID;      // DICOM: the series read
  unsigned int DicomFiles{ 0 }; // DICOM: number of slice files of that series

  // NIfTI and Analyze (depvr's own reader; docs/conventions.md "Space and voxels"): which
  // transform gave the geometry and which scaling the values.
  int SformCode{ -1 };    // NIfTI sform_code, qform_code (invalid codes read as 0, as nibabel); -1: not NIfTI
  int QformCode{ -1 };
  std::string AffineFrom; // "sform", "qform", "base" (NIfTI); "spm-origin", "image-centre" (Analyze)
  /** Both codes > 0: the largest distance between where the sform and the qform put a corner of
   * the volume, in mm and in voxels of the grid read; NaN otherwise. */
  double SformQformDifferenceMM{ std::numeric_limits<double>::quiet_NaN() };
  double SformQformDifferenceVoxels{ std::numeric_limits<double>::quiet_NaN() };
  std::string ScalingFrom; // "scl_slope", "funused1", "glmax/cal_max" or "none" (NIfTI, Analyze)
  double Slope{ 1.0 };     // value = Slope * stored + Intercept, in double
  double Intercept{ 0.0 };
  std::vector<int> SpmOrigin; // Analyze: the 1-based origin field (3 int16) as stored
  std::string Photometric;    // DICOM: MONOCHROME1 (low values displayed bright) or MONOCHROME2, ...
  std::string SpacingSource;  // DICOM: "PixelSpacing", "ImagerPixelSpacing" or "none" (1 mm)
};

/** How a volume is read: which frame of a 4D file, which DICOM series of a directory, and the
 * memory ceiling checked before allocation. */
struct ReadOptions
{
  uint64_t Frame{ 0 };
  std::string Series; // empty: the directory must hold exactly one series
  uint64_t MemoryLimitBytes{ kDefaultMemoryLimitBytes };
};

/** "8G", "512M", "100k" (powers of 1024) or a plain number of bytes; throws UserError(option). */
uint64_t
ParseMemorySize(const std::string & text, const std::string & option);

/** The DICOM series found in a directory (their SeriesInstanceUIDs), as identifiers that
 * ReadOptions::Series accepts. Files that the DICOM library cannot parse (or that crash it) are
 * skipped with a warning on stderr. */
std::vector<std::string>
ListDicomSeries(const std::string & directory);

/** Reads and checks the header: a readable file of a known format (a DICOM file, or a directory
 * holding a DICOM series), 2 to 4 dimensions, no empty axis, positive finite spacing, finite origin, a
 * non-singular orthonormal direction, and (uncompressed NIfTI) voxel data as long as the header
 * claims. Throws UserError("<path>", why). */
VolumeHeader
ReadVolumeHeader(const std::string & path, const ReadOptions & options = ReadOptions());

/** Reads a 3D volume as float (frame 0 of a 4D file), with the header checks, refusing files
 * above memoryLimitBytes before allocation. Throws UserError. */
VolumeType::Pointer
ReadVolume(const std::string & path, uint64_t memoryLimitBytes = kDefaultMemoryLimitBytes);

/** The one reader of every subcommand: NIfTI-1/2 (.nii, .nii.gz, .hdr/.img) and Analyze 7.5
 * (depvr's own reader, nibabel's rules: DESIGN.md 5), NRRD, MetaImage, a DICOM file or a DICOM
 * series given as a directory; always float with the file's scaling applied (NIfTI
 * scl_slope/scl_inter, SPM2's Analyze scale factor; DICOM values as pydicom gives them: Rescale
 * Slope/Intercept, RT Dose Grid Scaling); options.Frame of a 4D file. The DICOM library runs in a
 * child process, so no file can abort the caller. Throws UserError for anything wrong with the
 * input. */
VolumeType::Pointer
ReadVolume(const std::string & path, const ReadOptions & options);

using AffineTransformType = itk::MatrixOffsetTransformBase<double, 3, 3>;
/** Reads an ITK transform file holding one linear transform (rigid, similarity or affine;
 * reference point -> dependent point). Throws UserError. */
AffineTransformType::ConstPointer
ReadAffineTransform(const std::string & path);

/** Checks that a file can be created at path with a supported extension, before any work is
 * done. kind is "picture" (.png) or "map" (.nrrd, .mha, .nii, .nii.gz). Throws UserError. */
void
CheckOutputPath(const std::string & path, const std::string & option, bool allowPicture, bool allowMap);

/** Like CheckOutputPath for an ITK transform file (.tfm or .txt) or a JSON file (.json). */
void
CheckTransformOutputPath(const std::string & path, const std::string & option);
void
CheckJsonOutputPath(const std::string & path, const std::string & option);

/** The absolute, symlink-free path of a file that need not exist yet: realpath of the file when
 * it exists, else realpath of its directory plus its name; the path itself when neither resolves. */
std::string
ResolvedPath(const std::string & path);

/** A file a command will write, and the option that names it (for the error). */
struct NamedOutput
{
  std::string Option;
  std::string Path;
};

/** Refuses, before any work is done, an output that is a directory, that would overwrite one of
 * `inputs` (the files the command reads), or that names the same file as another output, also
 * when spelled through ., .., // or a symbolic link. Throws UserError. */
void
CheckDistinctOutputs(const std::vector<NamedOutput> & outputs, const std::vector<std::string> & inputs);

/** True when path ends (case-insensitively) with one of the map extensions. */
bool
IsMapPath(const std::string & path);
bool
IsPicturePath(const std::string & path);
/** True for .nii and .nii.gz (case-insensitively). */
bool
IsNiftiPath(const std::string & path);

/** Writes images to temporary names beside their destinations and renames them all only when
 * every write succeeded, so a failure leaves no output behind (DESIGN.md 3). */
class AtomicOutputs
{
public:
  AtomicOutputs() = default;
  AtomicOutputs(const AtomicOutputs &) = delete;
  AtomicOutputs &
  operator=(const AtomicOutputs &) = delete;
  ~AtomicOutputs(); // removes temporaries not committed

  void
  Write(const PictureType * image, const std::string & path);
  void
  Write(const RGBAImageType * image, const std::string & path);
  void
  Write(const FloatImageType * image, const std::string & path);
  void
  Write(const PointImageType * image, const std::string & path);
  void
  Write(const VolumeType * image, const std::string & path);
  /** A 4D NIfTI of equally sized frames (dim[0] = 4, dim[4] = frames.size()): pixdim[4] is
   * frameSpacing (seconds; NIfTI units mm and s) and descrip holds description (cut at 79
   * characters). Throws UserError when the frames differ in grid or the path is not NIfTI. */
  void
  WriteFrames(const std::vector<VolumeType::Pointer> & frames, double frameSpacing, const std::string & description,
              const std::string & path);
  void
  WriteText(const std::string & text, const std::string & path);
  /** An ITK transform file (fixed point -> moving point), readable by ReadAffineTransform, 3D
   * Slicer and ANTs. */
  void
  WriteTransform(const itk::TransformBaseTemplate<double> * transform, const std::string & path);

  /** Renames every temporary to its destination. */
  void
  Commit();

private:
  std::string
  Reserve(const std::string & path);
  template <typename TImage>
  void
  WriteImage(const TImage * image, const std::string & path);

  std::vector<std::pair<std::string, std::string>> m_Pending; // temporary, destination
};

} // namespace depvr

#endif
