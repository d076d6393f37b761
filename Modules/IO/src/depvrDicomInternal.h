#ifndef depvrDicomInternal_h
#define depvrDicomInternal_h

// Private to Modules/IO/src: the DICOM reader's parts.
//   depvrDicomFile.cxx     in a child process (depvrChildProcess.h): GDCM parses one file's
//                          header into a DicomFileInfo, or decodes its pixels to float
//   depvrDicomGeometry.cxx in depvr's process: what makes files one regular volume, its header
//                          (plain C++ over DicomFileInfo, no DICOM library)
//   depvrDicomSeries.cxx   in depvr's process: a directory's files and series, the reading
//
// GDCM never runs in depvr's own process: it asserts (SIGABRT) on files such as pydicom's
// rtdose_1frame.dcm and DICOMDIR-nooffset, and a crash in a child becomes one error line (a
// file given alone) or a warning and a skipped file (a directory).

#include "depvrVolumeIO.h"
#include "nlohmann/json.hpp"
#include <cstdint>
#include <string>
#include <vector>

namespace depvr
{
namespace io_detail
{
/** What a DICOM file's header says, as read by GDCM in a child process; nothing is interpreted
 * yet (the series logic decides what is readable). Vectors are empty when the attribute is absent. */
struct DicomFileInfo
{
  std::string Path;
  std::string Problem;        // non-empty: the file cannot be read, and why (parse failure, crash, bad value)
  bool Image{ false };        // has Rows and Columns: an image (not a DICOMDIR, report, plan, ...)
  std::string TransferSyntax; // (0002,0010); empty when the file meta information lacks it
  std::string SOPClassUID, Modality, SeriesUID, Photometric;
  unsigned int Rows{ 0 }, Columns{ 0 }, Samples{ 1 }, BitsAllocated{ 0 }, BitsStored{ 0 },
    PixelRepresentation{ 0 };
  uint64_t Frames{ 1 };             // NumberOfFrames (1 when absent or empty)
  std::vector<double> Position;     // ImagePositionPatient (x, y, z)
  std::vector<double> Orientation;  // ImageOrientationPatient (row direction, column direction)
  std::vector<double> PixelSpacing; // (between rows, between columns): PixelSpacing, else ImagerPixelSpacing
  std::string SpacingSource;        // "PixelSpacing" or "ImagerPixelSpacing"
  double SliceSpacing{ 0.0 };       // SpacingBetweenSlices, else SliceThickness; 0 when neither
  std::vector<double> FrameOffsets; // RT Dose: GridFrameOffsetVector (mm along the normal)
  // Enhanced multi-frame images: per frame (the frame's functional group, else the shared one).
  std::vector<double> FramePositions;     // 3 per frame
  std::vector<double> FrameOrientations;  // 6 per frame
  std::vector<double> FrameSpacings;      // 2 per frame
  std::vector<double> Slopes, Intercepts; // Rescale Slope/Intercept, 1 or Frames entries; empty: none
  bool HasDoseGridScaling{ false };
  double DoseGridScaling{ 1.0 };
  bool Mosaic{ false };      // ImageType holds MOSAIC (Siemens: one file tiles many slices)
  bool ModalityLUT{ false }; // a Modality LUT Sequence (0028,3000), which depvr does not apply
};

void
to_json(nlohmann::json & j, const DicomFileInfo & f);
void
from_json(const nlohmann::json & j, DicomFileInfo & f);

/** Whether the file is DICOM Part 10: 'DICM' at byte 128 (pydicom requires it too). Reads 132
 * bytes; no DICOM library is involved. */
bool
IsDicomFile(const std::string & path);

/** Implicit or explicit VR little endian, explicit big endian, deflated: the pixel data as
 * stored, not encapsulated. */
bool
IsNativeTransferSyntax(const std::string & uid);

/** A volume: its header and its files in slice order. */
struct DicomPlan
{
  VolumeHeader Header;
  std::vector<DicomFileInfo> Files;
};

// --- depvrDicomGeometry.cxx ---

/** An enhanced image's geometry from its functional groups where the top level has none;
 * returns "" or why its frames are not one volume (different orientations or pixel spacings). */
std::string
TakeFrameGeometry(DicomFileInfo & f);

/** One file: a single slice, or the frames of a multi-frame image placed by RT Dose's
 * GridFrameOffsetVector or an enhanced image's per-frame positions (else stacked at
 * SpacingBetweenSlices or SliceThickness, else 1 mm). Throws UserError(path, why). */
DicomPlan
PlanDicomFile(const std::string & path, const DicomFileInfo & f);

/** Several files of one series: single-frame slices of one size, orientation and pixel spacing,
 * sorted along their normal, distinct and evenly spaced. Throws UserError(directory, why). */
DicomPlan
PlanDicomSeries(const std::string & directory, const std::string & uid, std::vector<DicomFileInfo> files);

// --- depvrDicomFile.cxx: run only in a child process ---

/** The header of one file (GDCM reads up to the pixel data); Problem says why it cannot be
 * read. Never throws. */
DicomFileInfo
ParseDicomFile(const std::string & path);

/** Decodes the file's pixel data to float with the values pydicom gives (stored values, signed
 * per Pixel Representation, 1-bit as 0/1, then Rescale Slope/Intercept and RT Dose Grid
 * Scaling), writing Rows x Columns x Frames floats to out. Throws std::runtime_error(why) for
 * pixel data it cannot decode, including pixel data shorter than the header claims. */
void
DecodeDicomFile(const DicomFileInfo & f, float * out);

} // namespace io_detail
} // namespace depvr

#endif
