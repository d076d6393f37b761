// depvr colormap-metrics: the fusion maps measured side by side on the grid of (reference grey,
// dependent grey), with the bounds the perceptual map is built to meet (docs/conventions.md).
#include "depvrCLI.h"
#include "depvrColorMapMetrics.h"
#include "depvrCommands.h"
#include "depvrError.h"
#include "depvrFusionColorMap.h"
#include "nlohmann/json.hpp"
#include <cstdio>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace depvr
{
namespace
{
// The bounds for a map whose two channels can be read apart.
constexpr double kLightnessLeakBound = 2.0; // L* units
constexpr double kStepCVBound = 0.15;       // coefficient of variation
constexpr double kClipBound = 1.0 / 255.0;  // one 8-bit step

bool
MeetsBounds(const ColorMapMetrics & m)
{
  return m.LightnessLeak <= kLightnessLeakBound && m.DependentStepCV <= kStepCVBound &&
         m.ReferenceStepCV <= kStepCVBound && m.MaxClip <= kClipBound;
}

nlohmann::json
ToJson(const ColorMapMetrics & m)
{
  return { { "lightness_leak", m.LightnessLeak },
           { "lightness_leak_at_r", m.LightnessLeakReference },
           { "dependent_step_cv", m.DependentStepCV },
           { "dependent_step_cv_at_r", m.DependentStepCVReference },
           { "dependent_step_mean_de00", m.DependentStepMean },
           { "reference_step_cv", m.ReferenceStepCV },
           { "reference_step_cv_at_d", m.ReferenceStepCVDependent },
           { "reference_step_mean_de00", m.ReferenceStepMean },
           { "grey_step_cv", m.GreyStepCV },
           { "max_clip", m.MaxClip },
           { "max_clip_in_8bit_steps", m.MaxClip * 255.0 },
           { "deuteranopia_endpoints_min_de00", m.DeuteranopiaEndpoints },
           { "deuteranopia_endpoints_min_at_r", m.DeuteranopiaEndpointsReference },
           { "protanopia_endpoints_min_de00", m.ProtanopiaEndpoints },
           { "protanopia_endpoints_min_at_r", m.ProtanopiaEndpointsReference },
           { "deuteranopia_min_step_de00", m.DeuteranopiaMinStep },
           { "protanopia_min_step_de00", m.ProtanopiaMinStep },
           { "meets_bounds", MeetsBounds(m) } };
}

std::string
Format(const char * format, double x)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, x);
  return buffer;
}
} // namespace

int
RunColorMapMetrics(const std::vector<std::string> & args)
{
  bool json = false;
  double saturation = 1.0;
  CLI::App app(
    "Measure the fusion colour maps (hsv, perceptual) on a 101 x 101 grid of (reference grey r,\n"
    "dependent grey d) in [0,1]^2: the colours rounded to 8 bits as in a picture and read as sRGB,\n"
    "differences in CIEDE2000, colour blindness simulated after Machado et al. (2009).",
    "depvr colormap-metrics");
  app.add_flag("--json", json, "print JSON on stdout instead of the table");
  app.add_option("--saturation", saturation, "saturation of both maps (as render's --saturation), [0,1]")
    ->capture_default_str();
  if (!ParseArguments(app, args))
    return kExitSuccess;
  if (!(saturation >= 0.0 && saturation <= 1.0))
    throw UserError("--saturation", "must be in [0, 1]");

  const std::vector<FusionColorMapEnums::ColorMap> maps{ FusionColorMapEnums::ColorMap::HSV,
                                                         FusionColorMapEnums::ColorMap::Perceptual };
  std::vector<ColorMapMetrics> metrics;
  for (const auto map : maps)
  {
    metrics.push_back(MeasureFusionColorMap([map, saturation](double r, double d, bool defined)
                                            { return FusionColor(map, r, d, defined, saturation); }));
  }
  if (json)
  {
    nlohmann::json j;
    j["depvr_version"] = DEPVR_VERSION;
    j["grid"] = { { "points_per_axis", kColorMapGridSize },
                  { "step", static_cast<double>(kColorMapStep) / (kColorMapGridSize - 1) },
                  { "dependent_step_r_from", kColorMapDependentStepMinimumReference } };
    j["saturation"] = saturation;
    j["bounds"] = { { "lightness_leak", kLightnessLeakBound },
                    { "dependent_step_cv", kStepCVBound },
                    { "reference_step_cv", kStepCVBound },
                    { "max_clip", kClipBound } };
    for (std::size_t i = 0; i < maps.size(); ++i)
      j["maps"][ToString(maps[i])] = ToJson(metrics[i]);
    std::cout << j.dump(2) << std::endl;
    return kExitSuccess;
  }
  struct Row
  {
    std::string Label, Bound;
    std::function<std::string(const ColorMapMetrics &)> Value;
  };
  const std::vector<Row> rows = {
    { "L* leak: max over r of the range of L* over d", "<= 2",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.LightnessLeak); } },
    { "CV of dE00 of d steps of 0.1, max over r in [0.2,1]", "<= 0.15",
      [](const ColorMapMetrics & m) { return Format("%.3f", m.DependentStepCV); } },
    { "CV of dE00 of r steps of 0.1, max over d", "<= 0.15",
      [](const ColorMapMetrics & m) { return Format("%.3f", m.ReferenceStepCV); } },
    { "CV of dE00 of r steps of the undefined grey", "",
      [](const ColorMapMetrics & m) { return Format("%.3f", m.GreyStepCV); } },
    { "mean dE00 of a d step of 0.1 (r in [0.2,1])", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.DependentStepMean); } },
    { "mean dE00 of an r step of 0.1", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.ReferenceStepMean); } },
    { "largest clip to the sRGB cube, in 1/255", "<= 1",
      [](const ColorMapMetrics & m) { return Format("%.3f", m.MaxClip * 255.0); } },
    { "deuteranopia: min dE00 of d=0 vs d=1, r in [0.2,1]", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.DeuteranopiaEndpoints); } },
    { "protanopia: min dE00 of d=0 vs d=1, r in [0.2,1]", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.ProtanopiaEndpoints); } },
    { "deuteranopia: min dE00 of a d step of 0.1", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.DeuteranopiaMinStep); } },
    { "protanopia: min dE00 of a d step of 0.1", "",
      [](const ColorMapMetrics & m) { return Format("%.2f", m.ProtanopiaMinStep); } },
    { "meets the bounds", "",
      [](const ColorMapMetrics & m) { return std::string(MeetsBounds(m) ? "yes" : "no"); } },
  };
  std::cout << "Fusion maps at saturation " << saturation << ", " << kColorMapGridSize << " x "
            << kColorMapGridSize << " grid of (r, d); dE00 = CIEDE2000 of the 8-bit colours read as sRGB\n";
  char line[256];
  std::snprintf(line, sizeof(line), "%-52s %10s %11s  %s\n", "", "hsv", "perceptual", "bound");
  std::cout << line;
  for (const Row & row : rows)
  {
    std::snprintf(line, sizeof(line), "%-52s %10s %11s", row.Label.c_str(), row.Value(metrics[0]).c_str(),
                  row.Value(metrics[1]).c_str());
    std::cout << line << (row.Bound.empty() ? "" : "  " + row.Bound) << '\n';
  }
  return kExitSuccess;
}

} // namespace depvr
