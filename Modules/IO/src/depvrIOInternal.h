#ifndef depvrIOInternal_h
#define depvrIOInternal_h

// Private to Modules/IO/src (not in include/, not installed): what the IO module's files share.
//   depvrIOInternal.cxx      the helpers below (names, paths, ITK messages, QuietStderr)
//   depvrVolumeIO.cxx        reading volumes: ReadVolumeHeader, ReadVolume, geometry and memory checks
//   depvrNiftiHeader.cxx     NIfTI-1, NIfTI-2 and Analyze 7.5 headers by nibabel's rules (depvr's own)
//   depvrNiftiReader.cxx     their voxels
//   depvrFormatChecks.cxx    MetaImage header and length checks made before ITK reads a file
//   depvrDicomSeries.cxx     DICOM: a directory's files and series, reading (depvrDicomInternal.h)
//   depvrDicomGeometry.cxx   DICOM: what makes files one regular volume, and its header
//   depvrDicomFile.cxx       DICOM: GDCM parsing one file and decoding its pixels (child process only)
//   depvrChildProcess.cxx    running a function in a forked child and reading its messages
//   depvrTransformIO.cxx     ReadAffineTransform and its parameter-text checks
//   depvrOutputPaths.cxx     CheckOutputPath, CheckDistinctOutputs, ResolvedPath, the extension tests
//   depvrAtomicOutputs.cxx   AtomicOutputs
// The namespace is io_detail, not detail: the Rendering module's depvr::detail is linked into the
// same programs, and two helpers of one signature there (a Lower, a Describe) would be one symbol.

#include "depvrVolumeIO.h"
#include "itkMacro.h"
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace depvr
{
namespace io_detail
{
// --- depvrIOInternal.cxx ---

std::string
Lower(std::string s);

bool
EndsWith(const std::string & s, const std::string & suffix);

/** The first line of an ITK exception, without file and line noise. */
std::string
Describe(const itk::ExceptionObject & e);

/** A regular, readable, non-empty file; throws UserError(path, why). */
void
CheckReadableFile(const std::string & path);

/** "." for a bare name, "/" for a file at the root. */
std::string
DirectoryOf(const std::string & path);

std::string
BaseName(const std::string & path);

bool
IsDirectory(const std::string & path);

/** Silences stderr (fd 2) for its lifetime: ITK's NIfTI and MetaIO libraries print their own
 * diagnostics there, and the contract allows exactly one error line (DESIGN.md 3). */
class QuietStderr
{
public:
  QuietStderr();
  ~QuietStderr();
  QuietStderr(const QuietStderr &) = delete;
  QuietStderr &
  operator=(const QuietStderr &) = delete;

private:
  int m_Saved{ -1 };
};

// --- depvrVolumeIO.cxx: checks of a header, shared with the DICOM reader ---

/** No empty axis, positive finite spacing, finite origin, a non-singular orthonormal direction. */
void
CheckGeometry(VolumeHeader & h);

/** Voxels of the 3D frame that will be read. */
uint64_t
FrameVoxels(const VolumeHeader & h);

void
CheckMemory(const VolumeHeader & h, uint64_t voxels, uint64_t limit);

void
CheckFrame(const VolumeHeader & h, uint64_t frame);

// --- depvrFormatChecks.cxx ---

/** A MetaImage (.mha/.mhd) header must be text up to its ElementDataFile line. */
void
CheckMetaImageHeaderText(const std::string & path);

/** Uncompressed MetaImage: the data are at least as long as the header claims. */
void
CheckDataLength(const std::string & path);

// --- depvrNiftiHeader.cxx ---

/** Where a NIfTI/Analyze file's voxels are and how they are stored, from its header. */
struct NiftiLayout
{
  std::string DataPath;   // the file holding the voxels: the .nii itself, or the pair's .img
  uint64_t Offset{ 0 };   // bytes before them (decompressed)
  bool Swap{ false };     // stored in the other byte order
  int DataType{ 0 };      // NIfTI datatype code (Analyze shares those it has)
  unsigned int TypeBytes{ 0 };
  std::string TypeName;   // "int16", ... (nibabel's names), for messages
  std::array<uint64_t, 7> Size{ { 1, 1, 1, 1, 1, 1, 1 } }; // dim[1..7], 1 beyond dim[0]
  double Affine[3][4] = {}; // RAS mm of voxel (i, j, k): the transform used
};

/** The header and layout of a NIfTI-1/2 or Analyze file (given as .nii, .hdr or .img), with
 * its geometry checked (CheckGeometry, sheared affines refused). Throws UserError. */
VolumeHeader
ParseNiftiHeader(const std::string & path, NiftiLayout & layout);

/** Whether the file starts with the gzip magic bytes. */
bool
IsGzipFile(const std::string & path);

/** Files depvr's own reader serves: named .nii, .nii.gz, .hdr, .img (either also .gz) or .nia,
 * or, under another name that is not NRRD or MetaImage, starting with a NIfTI-1/2 header. */
bool
IsNiftiFamilyFile(const std::string & path);

// --- depvrNiftiReader.cxx ---

/** ReadVolumeHeader of such a file (an uncompressed one's data length checked too). */
VolumeHeader
ReadNiftiHeader(const std::string & path);

/** ReadVolume of such a file: options.Frame as float, scaled in double, NaN kept. */
VolumeType::Pointer
ReadNiftiVolume(const std::string & path, const ReadOptions & options);

// --- depvrDicomSeries.cxx (with depvrDicomGeometry.cxx, depvrDicomFile.cxx, depvrChildProcess.cxx) ---

/** Whether ReadVolume reads path as DICOM: a directory, or a file with 'DICM' at byte 128. */
bool
IsDicomInput(const std::string & path);

/** The header of a DICOM file, or of the series of a directory that options.Series chooses. */
VolumeHeader
ReadDicomHeader(const std::string & path, const ReadOptions & options);

/** ReadVolume of a DICOM file or directory: as float, values as pydicom gives them, evenly spaced. */
VolumeType::Pointer
ReadDicomVolume(const std::string & path, const ReadOptions & options);

/** Takes GDCM's ImageIO out of ITK's factory (once): ITK would otherwise try it, in depvr's own
 * process, on every file no other reader claims, and GDCM can abort the process. */
void
RemoveGDCMFromImageIOFactory();

} // namespace io_detail
} // namespace depvr

#endif
