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
/** \brief Default ceiling on the voxels of one volume read as float: refuses, before allocating,
 * files that would not fit next to the renderer's working set on a 24 GiB machine: 8 GiB.
 * \ingroup depvrIO */
constexpr uint64_t kDefaultMemoryLimitBytes = uint64_t{ 8 } << 30;

/** \brief What a file's header says, without reading the voxels.
 * \ingroup depvrIO
 * \sa ReadVolumeHeader */
struct VolumeHeader
{
  /** The file or DICOM directory as given. */
  std::string Path;
  /** The component type on disk, e.g. "int16". */
  std::string PixelType;     // component type on disk, e.g. "int16"
  /** Components per voxel (1 for scalar images). */
  unsigned int Components{ 1 };
  /** Bytes of one voxel on disk, all components together. */
  unsigned int ComponentBytes{ 4 }; // bytes of one voxel on disk (all components)
  /** Number of dimensions of the file (2 to 4). */
  unsigned int Dimensions{ 3 };
  /** Voxels along each dimension of the file. */
  std::vector<uint64_t> Size; // all dimensions of the file
  /** Voxel spacing along each dimension, in mm. */
  std::vector<double> Spacing;
  /** Centre of the first voxel, LPS in mm. */
  std::vector<double> Origin;
  /** Direction cosines of the voxel axes in LPS, row by row. */
  std::vector<std::vector<double>> Direction; // rows
  /** "NIfTI-1", "NIfTI-2", "Analyze 7.5", "NRRD", "MetaImage" or "DICOM". */
  std::string Format;         // "NIfTI-1", "NIfTI-2", "Analyze 7.5", "NRRD", "MetaImage", "DICOM"
  /** The size of the 4th dimension (1 for 2D and 3D images). */
  uint64_t Frames{ 1 };       // the 4th dimension's size (1 for 2D and 3D images)
  /** DICOM: the SeriesInstanceUID of the series read. */
  std::string SeriesUID;      // DICOM: the series read
  /** DICOM: the number of slice files of that series. */
  unsigned int DicomFiles{ 0 }; // DICOM: number of slice files of that series

  // NIfTI and Analyze (depvr's own reader; docs/conventions.md "Space and voxels"): which
  // transform gave the geometry and which scaling the values.
  /** NIfTI sform_code (invalid codes read as 0, as nibabel does); -1 when not NIfTI. */
  int SformCode{ -1 };    // NIfTI sform_code, qform_code (invalid codes read as 0, as nibabel); -1: not NIfTI
  /** NIfTI qform_code (invalid codes read as 0); -1 when not NIfTI. */
  int QformCode{ -1 };
  /** Which transform gave the geometry: "sform", "qform", "base" (NIfTI); "spm-origin", "image-centre" (Analyze). */
  std::string AffineFrom; // "sform", "qform", "base" (NIfTI); "spm-origin", "image-centre" (Analyze)
  /** Both codes > 0: the largest distance between where the sform and the qform put a corner of
   * the volume, in mm and in voxels of the grid read; NaN otherwise. */
  double SformQformDifferenceMM{ std::numeric_limits<double>::quiet_NaN() };
  /** The same distance in voxels of the grid read; NaN unless both codes > 0. */
  double SformQformDifferenceVoxels{ std::numeric_limits<double>::quiet_NaN() };
  /** Which field gave the scaling: "scl_slope", "funused1", "glmax/cal_max" or "none" (NIfTI, Analyze). */
  std::string ScalingFrom; // "scl_slope", "funused1", "glmax/cal_max" or "none" (NIfTI, Analyze)
  /** value = Slope * stored + Intercept, computed in double (default 1). */
  double Slope{ 1.0 };     // value = Slope * stored + Intercept, in double
  /** The offset of that scaling, in the volume's units (default 0). */
  double Intercept{ 0.0 };
  /** Analyze: the 1-based origin field (3 int16) as stored. */
  std::vector<int> SpmOrigin; // Analyze: the 1-based origin field (3 int16) as stored
  /** DICOM: MONOCHROME1 (low values displayed bright), MONOCHROME2, ... */
  std::string Photometric;    // DICOM: MONOCHROME1 (low values displayed bright) or MONOCHROME2, ...
  /** DICOM: where the pixel spacing came from: "PixelSpacing", "ImagerPixelSpacing" or "none" (1 mm). */
  std::string SpacingSource;  // DICOM: "PixelSpacing", "ImagerPixelSpacing" or "none" (1 mm)
};

/** \brief How a volume is read: which frame of a 4D file, which DICOM series of a directory, and the
 * memory ceiling checked before allocation.
 * \ingroup depvrIO
 * \sa ReadVolume */
struct ReadOptions
{
  /** The 0-based frame of a 4D file to read (default 0). */
  uint64_t Frame{ 0 };
  /** The DICOM series (SeriesInstanceUID) of a directory; empty (default): the directory must hold exactly one series. */
  std::string Series; // empty: the directory must hold exactly one series
  /** Ceiling in bytes on the float volume, checked before allocation (default kDefaultMemoryLimitBytes, 8 GiB). */
  uint64_t MemoryLimitBytes{ kDefaultMemoryLimitBytes };
};

/** \brief "8G", "512M", "100k" (powers of 1024) or a plain number of bytes; throws UserError(option).
 * \ingroup depvrIO */
uint64_t
ParseMemorySize(const std::string & text, const std::string & option);

/** \brief The DICOM series found in a directory (their SeriesInstanceUIDs), as identifiers that
 * ReadOptions::Series accepts. Files that the DICOM library cannot parse (or that crash it) are
 * skipped with a warning on stderr.
 * \ingroup depvrIO */
std::vector<std::string>
ListDicomSeries(const std::string & directory);

/** \brief Reads and checks the header: a readable file of a known format (a DICOM file, or a directory
 * holding a DICOM series), 2 to 4 dimensions, no empty axis, positive finite spacing, finite origin, a
 * non-singular orthonormal direction, and (uncompressed NIfTI) voxel data as long as the header
 * claims. Throws UserError("<path>", why).
 * \ingroup depvrIO
 * \sa ReadVolume */
VolumeHeader
ReadVolumeHeader(const std::string & path, const ReadOptions & options = ReadOptions());

/** \brief Reads a 3D volume as float (frame 0 of a 4D file), with the header checks, refusing files
 * above memoryLimitBytes (bytes) before allocation. Throws UserError.
 * \ingroup depvrIO */
VolumeType::Pointer
ReadVolume(const std::string & path, uint64_t memoryLimitBytes = kDefaultMemoryLimitBytes);

/** \brief The one reader of every subcommand: NIfTI-1/2 (.nii, .nii.gz, .hdr/.img) and Analyze 7.5
 * (depvr's own reader, nibabel's rules: DESIGN.md 5), NRRD, MetaImage, a DICOM file or a DICOM
 * series given as a directory; always float with the file's scaling applied (NIfTI
 * scl_slope/scl_inter, SPM2's Analyze scale factor; DICOM values as pydicom gives them: Rescale
 * Slope/Intercept, RT Dose Grid Scaling); options.Frame of a 4D file. The DICOM library runs in a
 * child process, so no file can abort the caller. Throws UserError for anything wrong with the
 * input.
 * \code
 * depvr::ReadOptions options;
 * options.Frame = 2; // the third frame of a 4D PET
 * depvr::VolumeType::Pointer pet = depvr::ReadVolume("pet.nii.gz", options);
 * \endcode
 * \ingroup depvrIO
 * \sa ReadVolumeHeader, ReadOptions */
VolumeType::Pointer
ReadVolume(const std::string & path, const ReadOptions & options);

/** The linear transforms depvr reads and writes (3D, double). */
using AffineTransformType = itk::MatrixOffsetTransformBase<double, 3, 3>;
/** \brief Reads an ITK transform file holding one linear transform (rigid, similarity or affine;
 * reference point -> dependent point). Throws UserError.
 * \ingroup depvrIO
 * \sa AtomicOutputs::WriteTransform */
AffineTransformType::ConstPointer
ReadAffineTransform(const std::string & path);

/** \brief Checks that a file can be created at path with a supported extension, before any work is
 * done. kind is "picture" (.png) or "map" (.nrrd, .mha, .nii, .nii.gz); `option` names the option in the error. Throws UserError.
 * \ingroup depvrIO */
void
CheckOutputPath(const std::string & path, const std::string & option, bool allowPicture, bool allowMap);

/** \brief Like CheckOutputPath for an ITK transform file (.tfm or .txt) (CheckTransformOutputPath).
 * \ingroup depvrIO */
void
CheckTransformOutputPath(const std::string & path, const std::string & option);
/** \brief Like CheckOutputPath for a JSON file (.json).
 * \ingroup depvrIO */
void
CheckJsonOutputPath(const std::string & path, const std::string & option);

/** \brief The absolute, symlink-free path of a file that need not exist yet: realpath of the file when
 * it exists, else realpath of its directory plus its name; the path itself when neither resolves.
 * \ingroup depvrIO */
std::string
ResolvedPath(const std::string & path);

/** \brief A file a command will write, and the option that names it (for the error).
 * \ingroup depvrIO
 * \sa CheckDistinctOutputs */
struct NamedOutput
{
  /** The command-line option naming the file, e.g. "--output". */
  std::string Option;
  /** The file's path as given. */
  std::string Path;
};

/** \brief Refuses, before any work is done, an output that is a directory, that would overwrite one of
 * `inputs` (the files the command reads), or that names the same file as another output, also
 * when spelled through ., .., // or a symbolic link. Throws UserError.
 * \ingroup depvrIO */
void
CheckDistinctOutputs(const std::vector<NamedOutput> & outputs, const std::vector<std::string> & inputs);

/** \brief True when path ends (case-insensitively) with one of the map extensions (.nrrd, .mha, .nii, .nii.gz).
 * \ingroup depvrIO */
bool
IsMapPath(const std::string & path);
/** \brief True when path ends (case-insensitively) with .png.
 * \ingroup depvrIO */
bool
IsPicturePath(const std::string & path);
/** \brief True for .nii and .nii.gz (case-insensitively).
 * \ingroup depvrIO */
bool
IsNiftiPath(const std::string & path);

/** \class AtomicOutputs
 * \brief Writes images to temporary names beside their destinations and renames them all only when
 * every write succeeded, so a failure leaves no output behind (DESIGN.md 3).
 *
 * Each Write reserves a temporary file in the destination's directory (same extension, so ITK
 * picks the format) and writes it at once, compressed where the format allows; Commit renames
 * them all; the destructor removes those not committed.
 * \ingroup depvrIO */
class AtomicOutputs
{
public:
  /** An empty set of outputs. */
  AtomicOutputs() = default;
  AtomicOutputs(const AtomicOutputs &) = delete;
  AtomicOutputs &
  operator=(const AtomicOutputs &) = delete;
  /** Removes the temporaries not committed. */
  ~AtomicOutputs(); // removes temporaries not committed

  /** Writes an 8-bit RGB picture (.png) to a temporary for path. Throws UserError. */
  void
  Write(const PictureType * image, const std::string & path);
  /** Writes a float RGBA image (a map) to a temporary for path. Throws UserError. */
  void
  Write(const RGBAImageType * image, const std::string & path);
  /** Writes a 2D float map (e.g. depth in mm) to a temporary for path. Throws UserError. */
  void
  Write(const FloatImageType * image, const std::string & path);
  /** Writes a 2D map of 3D points (LPS mm) to a temporary for path. Throws UserError. */
  void
  Write(const PointImageType * image, const std::string & path);
  /** Writes a 3D float volume to a temporary for path. Throws UserError. */
  void
  Write(const VolumeType * image, const std::string & path);
  /** A 4D NIfTI of equally sized frames (dim[0] = 4, dim[4] = frames.size()): pixdim[4] is
   * frameSpacing (seconds; NIfTI units mm and s) and descrip holds description (cut at 79
   * characters). Throws UserError when the frames differ in grid or the path is not NIfTI. */
  void
  WriteFrames(const std::vector<VolumeType::Pointer> & frames, double frameSpacing, const std::string & description,
              const std::string & path);
  /** Writes text as it is (e.g. JSON) to a temporary for path. Throws UserError. */
  void
  WriteText(const std::string & text, const std::string & path);
  /** An ITK transform file (fixed point -> moving point), readable by ReadAffineTransform, 3D
   * Slicer and ANTs. */
  void
  WriteTransform(const itk::TransformBaseTemplate<double> * transform, const std::string & path);

  /** Renames every temporary to its destination, all or nothing: when one rename fails, the
   * destinations renamed before it get their previous contents back (or are removed if they did
   * not exist) and a UserError names the one that failed. */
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
