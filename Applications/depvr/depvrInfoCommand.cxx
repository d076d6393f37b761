#include "depvrBackgroundEstimate.h"
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrVolumeIO.h"
#include "depvrVolumeStatistics.h"
#include "nlohmann/json.hpp"
#include <cmath>
#include <iostream>

namespace depvr
{
namespace
{
/** Letters of the directions the index axes point to (nibabel's convention: "RAS" for a
 * NIfTI in standard orientation; ITK's identity direction is "LPS"). */
std::string
OrientationCode(const std::vector<std::vector<double>> & rows)
{
  std::string code;
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    unsigned int best = 0;
    for (unsigned int r = 1; r < 3; ++r)
    {
      if (std::abs(rows[r][axis]) > std::abs(rows[best][axis]))
      {
        best = r;
      }
    }
    const bool positive = rows[best][axis] > 0.0;
    const char * letters[3][2] = { { "R", "L" }, { "A", "P" }, { "I", "S" } };
    code += letters[best][positive ? 1 : 0];
  }
  return code;
}
} // namespace

int
RunInfo(const std::vector<std::string> & args)
{
  std::string path;
  ReadOptions read;
  std::string memory = "8G";
  CLI::App app("Print a volume's geometry and value range as JSON on stdout.", "depvr info");
  app.add_option("file", path, "volume (NIfTI, NRRD, MetaImage, DICOM) or a directory holding a DICOM series")->required();
  AddFrameOption(app, "--frame", read.Frame, "frame of a 4D image whose value range is reported");
  app.add_option("--series", read.Series, "DICOM series of a directory with several (the error lists them)");
  app.add_option("--memory-limit", memory, "largest volume read, as float (e.g. 8G, 512M)")->capture_default_str();
  if (!ParseArguments(app, args))
  {
    return kExitSuccess;
  }
  read.MemoryLimitBytes = ParseMemorySize(memory, "--memory-limit");
  const VolumeHeader h = ReadVolumeHeader(path, read);
  const VolumeType::Pointer image = ReadVolume(path, read);
  double lo, hi;
  FiniteRange(image, lo, hi);
  nlohmann::json j;
  j["file"] = path;
  j["dimensions"] = h.Dimensions;
  j["size"] = h.Size;
  j["spacing"] = h.Spacing;
  // x + 0.0 turns -0.0 (NIfTI's negated axes) into 0.0: "-0.0" in JSON only puzzles readers.
  auto positiveZero = [](std::vector<double> v) {
    for (double & x : v)
      x += 0.0;
    return v;
  };
  j["origin"] = positiveZero(h.Origin);
  nlohmann::json direction = nlohmann::json::array();
  for (const auto & row : h.Direction)
    direction.push_back(positiveZero(row));
  j["direction"] = direction;
  j["pixel_type"] = h.PixelType;
  j["components"] = h.Components;
  j["frames"] = h.Frames;
  j["frame"] = read.Frame;
  j["format"] = h.Format;
  if (h.Format == "DICOM")
  {
    j["series_uid"] = h.SeriesUID;
    j["dicom_files"] = h.DicomFiles;
    // MONOCHROME1: the values are as stored (not inverted); the file asks for low values bright.
    j["photometric"] = h.Photometric;
    j["spacing_source"] = h.SpacingSource;
  }
  if (h.Dimensions >= 3)
  {
    j["orientation"] = OrientationCode(h.Direction);
  }
  const auto finiteOrNull = [](double v) { return std::isfinite(v) ? nlohmann::json(v + 0.0) : nlohmann::json(nullptr); };
  if (h.SformCode >= 0) // NIfTI: both codes and the transform used (docs/conventions.md)
  {
    j["sform_code"] = h.SformCode;
    j["qform_code"] = h.QformCode;
    j["affine_from"] = h.AffineFrom;
    j["sform_qform_difference_mm"] = finiteOrNull(h.SformQformDifferenceMM);
    j["sform_qform_difference_voxels"] = finiteOrNull(h.SformQformDifferenceVoxels);
    if (h.SformQformDifferenceVoxels > 1.0)
    {
      std::cerr << "depvr: warning: " << path << ": the sform and the qform disagree by " << h.SformQformDifferenceMM
                << " mm (" << h.SformQformDifferenceVoxels << " voxels); the sform is used, as by nibabel, FSL and SPM"
                << std::endl;
    }
  }
  else if (!h.AffineFrom.empty()) // Analyze 7.5, read as SPM2
  {
    j["affine_from"] = h.AffineFrom;
    j["spm_origin"] = h.SpmOrigin;
  }
  if (!h.ScalingFrom.empty())
  {
    j["scaling_from"] = h.ScalingFrom;
    j["scaling"] = { h.Slope, h.Intercept };
  }
  j["value_range"] = { std::isnan(lo) ? nlohmann::json(nullptr) : nlohmann::json(lo + 0.0),
                       std::isnan(hi) ? nlohmann::json(nullptr) : nlohmann::json(hi + 0.0) };
  // What the default transfer functions take for the background (docs/conventions.md, Defaults).
  const BackgroundEstimate background = EstimateBackground(image);
  j["background"] = { { "level", background.Level + 0.0 },
                      { "noise", background.Noise + 0.0 },
                      { "threshold", background.Threshold + 0.0 },
                      { "fraction", background.Fraction },
                      { "noisy", background.Noisy } };
  std::cout << j.dump(2) << std::endl;
  return kExitSuccess;
}

} // namespace depvr
