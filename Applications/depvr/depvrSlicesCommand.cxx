// depvr slices: the 2D fused ortho viewer (issue 6): axial, coronal and sagittal slices through a
// cursor, fused by the same colour table as the 3D picture (--fusion hsv or perceptual).
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrSlicePanel.h"
#include "depvrVolumeIO.h"
#include "nlohmann/json.hpp"
#include <cmath>
#include <limits.h>
#include <stdlib.h>

namespace depvr
{
namespace
{
std::string
SlicesSidecarPath(const std::string & picture)
{
  const auto slash = picture.find_last_of('/');
  const auto dot = picture.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return picture + ".json";
  return picture.substr(0, dot) + ".json";
}
} // namespace

std::vector<double>
ParseWindowOption(const std::string & text, const char * option)
{
  std::vector<double> w;
  if (!text.empty())
  {
    w = ParseNumberList(text, 2, option);
    if (!(w[1] > w[0]))
      throw UserError(option, "LOW must be below HIGH");
  }
  return w;
}

int
RunSlices(const std::vector<std::string> & args)
{
  std::string referencePath, dependentPath, transformPath, output, cursorText, display = "radiological";
  std::string refWindow, depWindow, refMode = "clamp", depMode = "clamp", memory = "8G", fusion = "hsv";
  ReadOptions referenceRead, dependentRead;
  double saturation = 1.0, spacing = 0.0;
  CLI::App app("The 2D fused viewer: axial, coronal and sagittal slices through a cursor, fused by a colour table\n"
               "of the 3D picture: hsv (V: reference, H: dependent, S: where the dependent is above its window) or\n"
               "perceptual (CIELAB lightness: reference, hue: dependent, grey where the dependent is undefined).",
               "depvr slices");
  app.add_option("--reference,-r", referencePath, "reference volume (MRI)")->required();
  app.add_option("--dependent,-d", dependentPath, "dependent volume (PET)")->required();
  app.add_option("--transform", transformPath, "ITK transform file: reference point -> dependent point");
  app.add_option("--output,-o", output, "panel to write (.png; a .json sidecar goes beside it)")->required();
  app.add_option("--cursor", cursorText, "X,Y,Z in LPS mm (default: the centre of the reference domain)");
  app.add_option("--display", display, "radiological (patient's right on the left) | neurological")
    ->capture_default_str();
  app.add_option("--ref-window", refWindow, "LOW,HIGH of the reference grey scale (default: P1,P99 of non-zero voxels)");
  app.add_option("--dep-window", depWindow, "LOW,HIGH of the dependent hue scale (default: P1,P99 of non-zero voxels)");
  app.add_option("--ref-window-mode", refMode, "clamp | zero (values outside the window)")->capture_default_str();
  app.add_option("--dep-window-mode", depMode, "clamp | zero (values outside the window)")->capture_default_str();
  app.add_option("--fusion", fusion, "hsv | perceptual: the colour table of the slices and of the colour bar")
    ->capture_default_str();
  app.add_option("--saturation", saturation,
                 "where the dependent is defined, [0,1]: HSV saturation (perceptual: fraction of the map's chroma)")
    ->capture_default_str();
  app.add_option("--spacing", spacing, "mm per slice pixel (0: the reference's finest spacing)")
    ->capture_default_str();
  app.add_option("--memory-limit", memory, "largest volume read, as float (e.g. 8G, 512M)")->capture_default_str();
  // The same volume selection as render, so that the slices can show what the 3D picture shows.
  AddFrameOption(app, "--reference-frame", referenceRead.Frame, "frame of a 4D reference");
  AddFrameOption(app, "--dependent-frame", dependentRead.Frame, "frame of a 4D dependent (e.g. a dynamic PET)");
  app.add_option("--reference-series", referenceRead.Series, "DICOM series of a reference directory with several");
  app.add_option("--dependent-series", dependentRead.Series, "DICOM series of a dependent directory with several");
  if (!ParseArguments(app, args))
    return kExitSuccess;

  SlicePanelOptions o;
  if (display != "radiological" && display != "neurological")
    throw UserError("--display", "'" + display + "' (expected radiological or neurological)");
  o.Radiological = display == "radiological";
  if (!(saturation >= 0.0 && saturation <= 1.0))
    throw UserError("--saturation", "must be in [0, 1]");
  o.Saturation = saturation;
  if (fusion != "hsv" && fusion != "perceptual")
    throw UserError("--fusion", "unknown fusion '" + fusion + "' (expected hsv or perceptual)");
  o.ColorMap = fusion == "perceptual" ? FusionColorMapEnums::ColorMap::Perceptual : FusionColorMapEnums::ColorMap::HSV;
  if (!(spacing >= 0.0) || !std::isfinite(spacing) || (spacing > 0.0 && spacing < 0.01))
    throw UserError("--spacing", "must be 0 or from 0.01 mm");
  o.Spacing = spacing;
  o.ReferenceWindow = ParseWindowOption(refWindow, "--ref-window");
  o.DependentWindow = ParseWindowOption(depWindow, "--dep-window");
  try
  {
    o.ReferenceMode = WindowLevelModeFromString(refMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--ref-window-mode", e.what());
  }
  try
  {
    o.DependentMode = WindowLevelModeFromString(depMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--dep-window-mode", e.what());
  }
  std::vector<double> cursor;
  if (!cursorText.empty())
    cursor = ParseNumberList(cursorText, 3, "--cursor");
  for (double c : cursor)
    if (std::abs(c) > 1e6)
      throw UserError("--cursor", "coordinates must be within 1e6 mm");
  const uint64_t limit = ParseMemorySize(memory, "--memory-limit");
  CheckOutputPath(output, "--output", true, false);
  CheckDistinctOutputs({ { "--output", output }, { "--output sidecar", SlicesSidecarPath(output) } },
                       { referencePath, dependentPath, transformPath });

  referenceRead.MemoryLimitBytes = limit;
  dependentRead.MemoryLimitBytes = limit;
  const VolumeType::Pointer reference = ReadVolume(referencePath, referenceRead);
  const VolumeType::Pointer dependent = ReadVolume(dependentPath, dependentRead);
  AffineTransformType::ConstPointer transform;
  if (!transformPath.empty())
    transform = ReadAffineTransform(transformPath);
  if (cursor.empty())
  {
    const auto box = DomainBox(reference);
    cursor = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]) };
  }
  o.Cursor = { { cursor[0], cursor[1], cursor[2] } };
  nlohmann::json info;
  PictureType::Pointer panel = SlicePanel(reference, dependent, transform, o, info);
  nlohmann::json sidecar;
  sidecar["depvr_version"] = DEPVR_VERSION;
  sidecar["command"] = "slices";
  sidecar["inputs"] = { { "reference", referencePath },
                        { "dependent", dependentPath },
                        { "reference_frame", referenceRead.Frame },
                        { "dependent_frame", dependentRead.Frame },
                        { "transform", transformPath.empty() ? nlohmann::json(nullptr) : nlohmann::json(transformPath) } };
  sidecar["parameters"] = info;
  sidecar["parameters"]["saturation"] = saturation;
  sidecar["parameters"]["ref_window_mode"] = refMode;
  sidecar["parameters"]["dep_window_mode"] = depMode;
  sidecar["picture"] = output;
  AtomicOutputs files;
  files.Write(panel, output);
  files.WriteText(sidecar.dump(2) + "\n", SlicesSidecarPath(output));
  files.Commit();
  return kExitSuccess;
}

} // namespace depvr
