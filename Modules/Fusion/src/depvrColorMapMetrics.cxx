#include "depvrColorMapMetrics.h"

#include "depvrPictures.h"
#include <algorithm>
#include <cmath>
#include <vector>

namespace depvr
{
namespace
{
struct Moments
{
  double Sum{ 0.0 }, SumSquares{ 0.0 };
  unsigned int Count{ 0 };
  void
  Add(double x)
  {
    Sum += x, SumSquares += x * x, ++Count;
  }
  double
  Mean() const
  {
    return Count > 0 ? Sum / Count : 0.0;
  }
  /** Population standard deviation over the mean; infinite when the mean is 0 (no step at all). */
  double
  CV() const
  {
    const double mean = Mean();
    if (!(mean > 0.0))
      return HUGE_VAL;
    const double variance = std::max(0.0, SumSquares / Count - mean * mean);
    return std::sqrt(variance) / mean;
  }
};

/** One grid point: what the picture stores, and how it is seen. */
struct Sample
{
  LabColorType Lab;                    // the 8-bit colour as sRGB
  LabColorType Deuteranope, Protanope; // the same, simulated
};
/** The colour as a picture stores it: each component rounded to 8 bits, back on [0,1]. */
RGBColorType
Bytes(const RGBColorType & c)
{
  return { { ToByte(c[0]) / 255.0, ToByte(c[1]) / 255.0, ToByte(c[2]) / 255.0 } };
}
} // namespace

ColorMapMetrics
MeasureFusionColorMap(const FusionColorMapFunction & map)
{
  constexpr unsigned int n = kColorMapGridSize;
  constexpr unsigned int step = kColorMapStep;
  auto coordinate = [](unsigned int i) { return static_cast<double>(i) / (n - 1); };
  ColorMapMetrics m;
  std::vector<Sample> grid(n * n); // index i (r) * n + j (d)
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j)
    {
      const RGBColorType c = map(coordinate(i), coordinate(j), true);
      for (int k = 0; k < 3; ++k)
      {
        m.MaxClip = std::max(m.MaxClip, std::max(-c[k], c[k] - 1.0));
      }
      const RGBColorType bytes = Bytes(c);
      Sample & s = grid[i * n + j];
      s.Lab = SRGBToLab(bytes);
      s.Deuteranope =
        LinearRGBToLab(SimulateColorVisionDeficiency(bytes, ColorVisionEnums::Deficiency::Deuteranopia));
      s.Protanope =
        LinearRGBToLab(SimulateColorVisionDeficiency(bytes, ColorVisionEnums::Deficiency::Protanopia));
    }
  auto at = [&](unsigned int i, unsigned int j) -> const Sample & { return grid[i * n + j]; };

  Moments allDependentSteps, allReferenceSteps;
  m.DeuteranopiaEndpoints = m.ProtanopiaEndpoints = HUGE_VAL;
  m.DeuteranopiaMinStep = m.ProtanopiaMinStep = HUGE_VAL;
  for (unsigned int i = 0; i < n; ++i)
  {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (unsigned int j = 0; j < n; ++j)
    {
      lo = std::min(lo, at(i, j).Lab[0]);
      hi = std::max(hi, at(i, j).Lab[0]);
    }
    if (hi - lo > m.LightnessLeak)
    {
      m.LightnessLeak = hi - lo;
      m.LightnessLeakReference = coordinate(i);
    }
    // The comparison with a tolerance: 0.2 is not a grid point in binary.
    if (coordinate(i) < kColorMapDependentStepMinimumReference - 1e-9)
      continue;
    Moments steps;
    for (unsigned int j = 0; j + step < n; ++j)
    {
      const double de = CIEDE2000(at(i, j).Lab, at(i, j + step).Lab);
      steps.Add(de);
      allDependentSteps.Add(de);
      m.DeuteranopiaMinStep =
        std::min(m.DeuteranopiaMinStep, CIEDE2000(at(i, j).Deuteranope, at(i, j + step).Deuteranope));
      m.ProtanopiaMinStep =
        std::min(m.ProtanopiaMinStep, CIEDE2000(at(i, j).Protanope, at(i, j + step).Protanope));
    }
    if (steps.CV() > m.DependentStepCV)
    {
      m.DependentStepCV = steps.CV();
      m.DependentStepCVReference = coordinate(i);
    }
    const double deuteranope = CIEDE2000(at(i, 0).Deuteranope, at(i, n - 1).Deuteranope);
    if (deuteranope < m.DeuteranopiaEndpoints)
    {
      m.DeuteranopiaEndpoints = deuteranope;
      m.DeuteranopiaEndpointsReference = coordinate(i);
    }
    const double protanope = CIEDE2000(at(i, 0).Protanope, at(i, n - 1).Protanope);
    if (protanope < m.ProtanopiaEndpoints)
    {
      m.ProtanopiaEndpoints = protanope;
      m.ProtanopiaEndpointsReference = coordinate(i);
    }
  }
  for (unsigned int j = 0; j < n; ++j)
  {
    Moments steps;
    for (unsigned int i = 0; i + step < n; ++i)
    {
      const double de = CIEDE2000(at(i, j).Lab, at(i + step, j).Lab);
      steps.Add(de);
      allReferenceSteps.Add(de);
    }
    if (steps.CV() > m.ReferenceStepCV)
    {
      m.ReferenceStepCV = steps.CV();
      m.ReferenceStepCVDependent = coordinate(j);
    }
  }
  {
    std::vector<LabColorType> grey(n);
    for (unsigned int i = 0; i < n; ++i)
    {
      grey[i] = SRGBToLab(Bytes(map(coordinate(i), 0.0, false)));
    }
    Moments steps;
    for (unsigned int i = 0; i + step < n; ++i)
    {
      steps.Add(CIEDE2000(grey[i], grey[i + step]));
    }
    m.GreyStepCV = steps.CV();
  }
  m.DependentStepMean = allDependentSteps.Mean();
  m.ReferenceStepMean = allReferenceSteps.Mean();
  return m;
}

} // namespace depvr
