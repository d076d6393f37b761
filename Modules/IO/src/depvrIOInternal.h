#ifndef depvrIOInternal_h
#define depvrIOInternal_h

// Private to Modules/IO/src (not in include/, not installed): what the IO module's files share.
//   depvrIOInternal.cxx      the helpers below (names, paths, ITK messages, QuietStderr)
//   depvrVolumeIO.cxx        reading volumes: ReadVolumeHeader, ReadVolume, geometry and memory checks
//   depvrFormatChecks.cxx    NIfTI and MetaImage header and length checks made before ITK reads a file
//   depvrDicomSeries.cxx     DICOM series discovery and choice, and reading a series
//   depvrTransformIO.cxx     ReadAffineTransform and its parameter-text checks
//   depvrOutputPaths.cxx     CheckOutputPath, CheckDistinctOutputs, ResolvedPath, the extension tests
//   depvrAtomicOutputs.cxx   AtomicOutputs
// The namespace is io_detail, not detail: the Rendering module's depvr::detail is linked into the
// same programs, and two helpers of one signature there (a Lower, a Describe) would be one symbol.

#include "depvrVolumeIO.h"
#include "itkMacro.h"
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

/** Uncompressed MetaImage and NIfTI: the data are at least as long as the header claims. */
void
CheckDataLength(const std::string & path);

/** The raw NIfTI-1 header's pixdim and orientation; returns the length in bytes the
 * (decompressed) file must reach, for CheckNiftiLength, or -1 when ITK's own checks apply. */
double
CheckNiftiHeader(const std::string & path);

/** Whether the file starts with the gzip magic bytes. */
bool
IsGzip(const std::string & path);

/** The (decompressed) file reaches `expected` bytes: a .nii.gz decompressed in full. */
void
CheckNiftiLength(const std::string & path, double expected);

// --- depvrDicomSeries.cxx ---

/** The header of the series of a directory that options.Series chooses, and its slice files. */
VolumeHeader
ReadDicomHeader(const std::string & directory, const ReadOptions & options, std::vector<std::string> & files);

/** ReadVolume of a directory: the chosen series as float, rescaled, evenly spaced. */
VolumeType::Pointer
ReadDicomVolume(const std::string & path, const ReadOptions & options);

} // namespace io_detail
} // namespace depvr

#endif
