// DICOM geometry and checks in depvr's process (depvrDicomInternal.h): what makes one file or a
// series of files one regular volume, and the header of that volume. Plain C++ over the
// DicomFileInfo the child process sent: no DICOM library runs here.
#include "depvrDicomInternal.h"
#include "depvrIOInternal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace depvr
{
namespace io_detail
{
namespace
{
// Two slices closer than this along their normal are at the same position.
constexpr double kSamePositionMm = 1e-3;
// A slice may sit this fraction of the slice spacing away from an evenly spaced stack (DS
// values are written with few decimals); a missing slice is half a spacing or more.
constexpr double kStackTolerance = 1e-2;
// Direction cosines and pixel spacings of two slices that agree (pydicom's reference rounds
// them to 4 decimals).
constexpr double kOrientationTolerance = 1e-4;
constexpr double kPixelSpacingTolerance = 1e-4; // relative

using Vec3 = std::array<double, 3>;

Vec3
Sub(const Vec3 & a, const Vec3 & b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
double
Dot(const Vec3 & a, const Vec3 & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3
Cross(const Vec3 & a, const Vec3 & b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double
Norm(const Vec3 & a)
{
  return std::sqrt(Dot(a, a));
}
Vec3
At3(const std::vector<double> & v, std::size_t k)
{
  return { v[3 * k], v[3 * k + 1], v[3 * k + 2] };
}

std::string
Num(double v)
{
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/** Why depvr does not read this file's image, or "" when it does. */
std::string
Unreadable(const DicomFileInfo & f)
{
  static const std::set<std::string> encapsulated{
    "1.2.840.10008.1.2.5",    // RLE
    "1.2.840.10008.1.2.4.50", // JPEG baseline
    "1.2.840.10008.1.2.4.51", // JPEG extended
    "1.2.840.10008.1.2.4.57", // JPEG lossless
    "1.2.840.10008.1.2.4.70", // JPEG lossless, first-order prediction
    "1.2.840.10008.1.2.4.80", // JPEG-LS lossless
    "1.2.840.10008.1.2.4.81", // JPEG-LS near-lossless
    "1.2.840.10008.1.2.4.90", // JPEG 2000 lossless
    "1.2.840.10008.1.2.4.91", // JPEG 2000
  };
  if (!f.Problem.empty())
    return f.Problem;
  if (!f.Image)
    return "is not an image (no Rows and Columns; SOP class " +
           (f.SOPClassUID.empty() ? "none" : f.SOPClassUID) + ")";
  if (f.TransferSyntax.empty())
    return "its file meta information has no Transfer Syntax UID (0002,0010)";
  if (!IsNativeTransferSyntax(f.TransferSyntax) && encapsulated.count(f.TransferSyntax) == 0)
    return "transfer syntax " + f.TransferSyntax + " is not one depvr decodes";
  if (f.Rows == 0 || f.Columns == 0)
    return "has no pixels (" + std::to_string(f.Columns) + " x " + std::to_string(f.Rows) + ")";
  if (f.BitsAllocated != 1 && f.BitsAllocated != 8 && f.BitsAllocated != 16 && f.BitsAllocated != 32)
    return "Bits Allocated " + std::to_string(f.BitsAllocated) + " is not 1, 8, 16 or 32";
  if (f.Photometric.empty())
    return "has no Photometric Interpretation (0028,0004)";
  if (f.Samples == 1 && f.Photometric != "MONOCHROME1" && f.Photometric != "MONOCHROME2")
    return "photometric interpretation '" + f.Photometric +
           "' is not a grey-level image (its values are not intensities: MONOCHROME1 or MONOCHROME2 "
           "expected)";
  if (f.ModalityLUT)
    return "its values go through a Modality LUT Sequence (0028,3000), which depvr does not apply";
  if (f.Slopes.size() > 1 && f.Slopes.size() != f.Frames)
    return "has Rescale Slope/Intercept for some of its frames only";
  return "";
}

std::string
PixelTypeOf(const DicomFileInfo & f)
{
  const bool s = f.PixelRepresentation == 1;
  switch (f.BitsAllocated)
  {
    case 1:
      return "bit";
    case 8:
      return s ? "char" : "unsigned_char";
    case 16:
      return s ? "short" : "unsigned_short";
    case 32:
      return s ? "int" : "unsigned_int";
    default:
      return std::to_string(f.BitsAllocated) + "-bit";
  }
}

/** The unit row and column directions of an ImageOrientationPatient; throws why. */
void
InPlaneAxes(const std::vector<double> & o, Vec3 & row, Vec3 & column)
{
  row = { o[0], o[1], o[2] };
  column = { o[3], o[4], o[5] };
  const double r = Norm(row), c = Norm(column);
  if (!(r > 0.5 && c > 0.5) || !std::isfinite(r) || !std::isfinite(c))
  {
    throw std::runtime_error("ImageOrientationPatient does not hold two direction vectors");
  }
  for (int i = 0; i < 3; ++i)
  {
    row[i] /= r;
    column[i] /= c;
  }
  if (std::abs(Dot(row, column)) > 1e-3) // CheckGeometry's tolerance of orthonormal columns
  {
    throw std::runtime_error("ImageOrientationPatient's row and column directions are not perpendicular");
  }
}

/** The signed step between evenly spaced positions along the unit normal, in their order.
 * `what` names the items ("slices", "frames"), `name(k)` one of them. Throws the reason they
 * are not one regular stack: two at one position, out of order, unevenly spaced, off the normal. */
template <typename TName>
double
StackStep(const std::vector<Vec3> & positions, const Vec3 & normal, const std::string & what, TName name)
{
  const std::size_t n = positions.size();
  std::vector<double> along(n);
  for (std::size_t k = 0; k < n; ++k)
    along[k] = Dot(Sub(positions[k], positions[0]), normal);
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    if (std::abs(along[k + 1] - along[k]) < kSamePositionMm)
    {
      throw std::runtime_error(name(k) + " and " + name(k + 1) + " are at the same position (" +
                               Num(Dot(positions[k], normal)) + " mm along the normal): several " + what +
                               " at one place (a 4D, multi-echo or diffusion series?) are not one volume");
    }
  }
  const double step = (along[n - 1] - along[0]) / static_cast<double>(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    if ((along[k + 1] - along[k] > 0) != (step > 0))
      throw std::runtime_error(what + " are not in order along their normal (" + name(k + 1) + ")");
  }
  double deviation = 0.0, shift = 0.0;
  for (std::size_t k = 0; k < n; ++k)
  {
    deviation = std::max(deviation, std::abs(along[k] - static_cast<double>(k) * step));
    const Vec3 d = Sub(positions[k], positions[0]);
    shift =
      std::max(shift, Norm(Sub(d, { along[k] * normal[0], along[k] * normal[1], along[k] * normal[2] })));
  }
  if (deviation > kStackTolerance * std::abs(step))
  {
    throw std::runtime_error(what + " are not evenly spaced (a missing slice?): positions deviate by up to " +
                             Num(deviation) + " mm from a step of " + Num(std::abs(step)) + " mm");
  }
  if (shift > kStackTolerance * std::abs(step))
  {
    throw std::runtime_error(what +
                             " are not stacked along their normal (a tilted gantry?): they shift by up to " +
                             Num(shift) + " mm within the slice plane");
  }
  return step;
}

void
SetAxes(VolumeHeader & h, const Vec3 & row, const Vec3 & column, const Vec3 & slice)
{
  h.Direction.assign(3, std::vector<double>(3, 0.0));
  for (int r = 0; r < 3; ++r)
  {
    h.Direction[r][0] = row[r];
    h.Direction[r][1] = column[r];
    h.Direction[r][2] = slice[r];
  }
}

/** The header fields every DICOM volume shares, from its first file. */
VolumeHeader
CommonHeader(const std::string & path, const DicomFileInfo & f, uint64_t slices)
{
  VolumeHeader h;
  h.Path = path;
  h.Format = "DICOM";
  h.SeriesUID = f.SeriesUID;
  h.Dimensions = 3;
  h.Components = f.Samples;
  h.ComponentBytes = std::max(1u, f.BitsAllocated / 8) * f.Samples;
  h.PixelType = PixelTypeOf(f);
  h.Photometric = f.Photometric;
  h.Size = { f.Columns, f.Rows, slices };
  h.Frames = 1;
  h.Origin = { 0.0, 0.0, 0.0 };
  h.SpacingSource = f.SpacingSource.empty() ? "none" : f.SpacingSource;
  // ITK's spacing is (between columns, between rows); PixelSpacing is (between rows, between columns).
  h.Spacing = { f.PixelSpacing.size() == 2 ? f.PixelSpacing[1] : 1.0,
                f.PixelSpacing.size() == 2 ? f.PixelSpacing[0] : 1.0,
                f.SliceSpacing > 0.0 ? f.SliceSpacing : 1.0 };
  return h;
}

} // namespace

/** An enhanced image's geometry from its functional groups where the top level has none (frame
 * 0's position, the orientation and pixel spacing all frames share); "" or why the frames are not
 * one volume. */
std::string
TakeFrameGeometry(DicomFileInfo & f)
{
  for (std::size_t k = 1; 2 * k + 1 < f.FrameSpacings.size(); ++k)
  {
    if (std::abs(f.FrameSpacings[2 * k] - f.FrameSpacings[0]) > kPixelSpacingTolerance * f.FrameSpacings[0] ||
        std::abs(f.FrameSpacings[2 * k + 1] - f.FrameSpacings[1]) >
          kPixelSpacingTolerance * f.FrameSpacings[1])
      return "frames of different pixel spacings (frame " + std::to_string(k) + ") are not one volume";
  }
  for (std::size_t k = 1; 6 * k + 5 < f.FrameOrientations.size(); ++k)
  {
    for (std::size_t i = 0; i < 6; ++i)
    {
      if (std::abs(f.FrameOrientations[6 * k + i] - f.FrameOrientations[i]) > kOrientationTolerance)
        return "frames of different orientations (frame " + std::to_string(k) + ") are not one volume";
    }
  }
  if (f.PixelSpacing.empty() && f.FrameSpacings.size() >= 2)
  {
    f.PixelSpacing.assign(f.FrameSpacings.begin(), f.FrameSpacings.begin() + 2);
    f.SpacingSource = "PixelSpacing";
  }
  if (f.Orientation.empty() && f.FrameOrientations.size() >= 6)
    f.Orientation.assign(f.FrameOrientations.begin(), f.FrameOrientations.begin() + 6);
  if (f.Position.empty() && f.FramePositions.size() >= 3)
    f.Position.assign(f.FramePositions.begin(), f.FramePositions.begin() + 3);
  return "";
}

/** One file: a single slice or the frames of a multi-frame image (RT Dose offsets, enhanced
 * per-frame positions, else stacked at SpacingBetweenSlices/SliceThickness or 1 mm). */
DicomPlan
PlanDicomFile(const std::string & path, const DicomFileInfo & f)
{
  const std::string why = Unreadable(f);
  if (!why.empty())
    throw UserError(path, why);
  VolumeHeader h = CommonHeader(path, f, f.Frames);
  h.DicomFiles = 1;
  if (f.Position.size() == 3)
    h.Origin = f.Position;
  Vec3 row{ 1, 0, 0 }, column{ 0, 1, 0 };
  bool oriented = false;
  if (f.Orientation.size() == 6)
  {
    try
    {
      InPlaneAxes(f.Orientation, row, column);
      oriented = true;
    }
    catch (const std::runtime_error & e)
    {
      throw UserError(path, e.what());
    }
  }
  Vec3 normal = Cross(row, column);
  const double n = Norm(normal);
  for (double & c : normal)
    c /= n > 0.0 ? n : 1.0;
  Vec3 slice = normal;
  if (f.Frames > 1 && oriented && f.Position.size() == 3)
  {
    std::vector<Vec3> positions;
    if (f.FramePositions.size() == 3 * f.Frames)
    {
      for (uint64_t k = 0; k < f.Frames; ++k)
        positions.push_back(At3(f.FramePositions, k));
    }
    else if (f.FrameOffsets.size() >= f.Frames)
    {
      // RT Dose: frame k lies GridFrameOffsetVector[k] - [0] along the normal from
      // ImagePositionPatient (the vector may be relative, starting at 0, or absolute).
      const Vec3 o{ h.Origin[0], h.Origin[1], h.Origin[2] };
      for (uint64_t k = 0; k < f.Frames; ++k)
      {
        const double d = f.FrameOffsets[k] - f.FrameOffsets[0];
        positions.push_back({ o[0] + d * normal[0], o[1] + d * normal[1], o[2] + d * normal[2] });
      }
    }
    if (!positions.empty())
    {
      try
      {
        const double step =
          StackStep(positions, normal, "frames", [](std::size_t k) { return "frame " + std::to_string(k); });
        h.Spacing[2] = std::abs(step);
        if (step < 0)
          slice = { -normal[0], -normal[1], -normal[2] };
      }
      catch (const std::runtime_error & e)
      {
        throw UserError(path, e.what());
      }
    }
  }
  SetAxes(h, row, column, slice);
  CheckGeometry(h);
  return { h, { f } };
}

/** Several files of one series: single-frame slices of one size, orientation and pixel
 * spacing, sorted along their normal, evenly spaced. */
DicomPlan
PlanDicomSeries(const std::string & directory, const std::string & uid, std::vector<DicomFileInfo> files)
{
  const std::string what = "DICOM series " + uid;
  for (const auto & f : files)
  {
    const std::string why = Unreadable(f);
    if (!why.empty())
      throw UserError(directory, what + ": " + BaseName(f.Path) + ": " + why);
    if (f.Frames != 1)
      throw UserError(directory, what + ": " + BaseName(f.Path) + " holds " + std::to_string(f.Frames) +
                                   " frames; a series of multi-frame files is not one volume");
    if (f.Mosaic)
      throw UserError(directory,
                      what + ": its files are Siemens mosaics (each tiles many slices), which depvr does "
                             "not unpack");
    if (f.Position.size() != 3 || f.Orientation.size() != 6)
      throw UserError(directory,
                      what + ": " + BaseName(f.Path) +
                        " has no ImagePositionPatient and ImageOrientationPatient, so its slices cannot be "
                        "placed");
  }
  const DicomFileInfo & a = files.front();
  for (const auto & f : files)
  {
    auto clash = [&](const std::string & which) {
      return UserError(directory, what + ": slices of different " + which + " (" + BaseName(a.Path) +
                                    " and " + BaseName(f.Path) + ") are not one volume");
    };
    if (f.Rows != a.Rows || f.Columns != a.Columns)
      throw clash("sizes");
    if (f.Samples != a.Samples || f.Photometric != a.Photometric)
      throw clash("photometric interpretations");
    for (int i = 0; i < 6; ++i)
    {
      if (std::abs(f.Orientation[i] - a.Orientation[i]) > kOrientationTolerance)
        throw clash("orientations");
    }
    if (f.PixelSpacing.size() != a.PixelSpacing.size())
      throw clash("pixel spacings");
    for (std::size_t i = 0; i < f.PixelSpacing.size(); ++i)
    {
      if (std::abs(f.PixelSpacing[i] - a.PixelSpacing[i]) >
          kPixelSpacingTolerance * std::abs(a.PixelSpacing[i]))
        throw clash("pixel spacings");
    }
  }
  Vec3 row, column;
  try
  {
    InPlaneAxes(a.Orientation, row, column);
  }
  catch (const std::runtime_error & e)
  {
    throw UserError(directory, what + ": " + BaseName(a.Path) + ": " + e.what());
  }
  Vec3 normal = Cross(row, column);
  const double n = Norm(normal);
  for (double & c : normal)
    c /= n;
  std::stable_sort(files.begin(), files.end(), [&normal](const DicomFileInfo & x, const DicomFileInfo & y) {
    return Dot(At3(x.Position, 0), normal) < Dot(At3(y.Position, 0), normal);
  });
  std::vector<Vec3> positions;
  for (const auto & f : files)
    positions.push_back(At3(f.Position, 0));
  VolumeHeader h = CommonHeader(directory, files.front(), files.size());
  h.DicomFiles = static_cast<unsigned int>(files.size());
  h.Origin = files.front().Position;
  try
  {
    h.Spacing[2] =
      StackStep(positions, normal, "slices", [&files](std::size_t k) { return BaseName(files[k].Path); });
  }
  catch (const std::runtime_error & e)
  {
    throw UserError(directory, what + ": " + e.what());
  }
  SetAxes(h, row, column, normal);
  CheckGeometry(h);
  return { h, files };
}

} // namespace io_detail
} // namespace depvr
