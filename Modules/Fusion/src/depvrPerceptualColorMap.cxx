#include "depvrPerceptualColorMap.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace depvr
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
/** The path's extent: from the low hue down to the high one (285 -> 35 through 160). */
constexpr double kHueArcDegrees = kPerceptualHueLowDegrees - kPerceptualHueHighDegrees;
static_assert(kHueArcDegrees > 0.0 && kHueArcDegrees < 360.0, "the hue path decreases by less than a turn");

// Table sizes. The chroma table: one entry per 0.25 of L*, the path's hues every 2 degrees. The
// lightness spacing: arc length over 1000 steps of L*, inverted into 1025 entries of r. The hue
// spacing: at 65 reference greys, arc length over 500 steps of the path (half a degree), inverted
// into 257 entries of d. Finer tables change no metric by more than 0.002 (measured).
constexpr double kChromaTableStep = 0.25; // L* units
constexpr int kPathHueSamples = 126;      // hues every 2 degrees along the 250-degree path
constexpr int kLightnessArcSteps = 1000;
constexpr int kLightnessHueSamples = 26; // hues every 10 degrees along the path
constexpr int kLightnessTableSize = 1025;
constexpr int kHueLevels = 65;
constexpr int kHueArcSteps = 500;
constexpr int kHueTableSize = 257;
/** The grey's share in the lightness spacing: the colours alone would space the grey of the
 * undefined dependent unevenly (CV of its CIEDE2000 steps of 0.1 in r: 0.17, colours 0.05), the
 * grey alone the colours (colours 0.18); at 0.4 both are about 0.10 (measured with
 * MeasureFusionColorMap). */
constexpr double kGreyWeight = 0.4;

double
Clamp01(double x)
{
  return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; // NaN -> 0
}

/** Hue (degrees, [0, 360)) at path parameter t in [0,1]. */
double
PathHue(double t)
{
  const double h = kPerceptualHueLowDegrees - kHueArcDegrees * t;
  return h < 0.0 ? h + 360.0 : h;
}

/** Inverts the increasing table s (s[0] = 0) of arc length at n + 1 equally spaced parameters in
 * [0, 1]: entry j of the result is the parameter where the length is j / (size - 1) of the total.
 * A path of no length (the black end) keeps the parameter as it is. */
std::vector<double>
InvertArcLength(const std::vector<double> & s, int size)
{
  const int n = static_cast<int>(s.size()) - 1;
  std::vector<double> inverse(size);
  for (int j = 0; j < size; ++j)
  {
    const double u = static_cast<double>(j) / (size - 1);
    if (!(s[n] > 0.0))
    {
      inverse[j] = u;
      continue;
    }
    const double target = s[n] * u;
    const int k = static_cast<int>(std::lower_bound(s.begin(), s.end(), target) - s.begin());
    if (k <= 0)
      inverse[j] = 0.0;
    else if (k > n)
      inverse[j] = 1.0;
    else
    {
      const double span = s[k] - s[k - 1];
      const double f = span > 0.0 ? (target - s[k - 1]) / span : 0.0;
      inverse[j] = (k - 1 + f) / n;
    }
  }
  inverse[0] = 0.0;
  inverse[size - 1] = 1.0;
  return inverse;
}

/** Linear reading of a table over [0, 1]. */
double
Read(const std::vector<double> & table, double u)
{
  const double x = u * static_cast<double>(table.size() - 1);
  const int i = std::min(static_cast<int>(x), static_cast<int>(table.size()) - 2);
  const double f = x - i;
  return table[i] + f * (table[i + 1] - table[i]);
}

/** The map's spacing, derived once from its definition (docs/conventions.md). */
struct Tables
{
  std::vector<double> Chroma;    // C(L) at L = i * kChromaTableStep, up to kPerceptualLightnessMax
  std::vector<double> Lightness; // L(r) at r = i / (kLightnessTableSize - 1)
  std::vector<std::vector<double>> Parameter; // path parameter t at (r level, d)

  double
  ChromaAt(double L) const
  {
    return Read(Chroma, std::min(1.0, std::max(0.0, L / kPerceptualLightnessMax)));
  }

  LabColorType
  PathColor(double L, double t) const
  {
    const double C = ChromaAt(L);
    const double h = PathHue(t) * kPi / 180.0;
    return { { L, C * std::cos(h), C * std::sin(h) } };
  }

  Tables()
  {
    // 1. Chroma: the smallest in-gamut chroma over the path's hues at each lightness, times the
    // fraction.
    const int chromaEntries = static_cast<int>(std::lround(kPerceptualLightnessMax / kChromaTableStep)) + 1;
    Chroma.resize(chromaEntries);
    for (int i = 0; i < chromaEntries; ++i)
    {
      const double L = kPerceptualLightnessMax * i / (chromaEntries - 1);
      double smallest = HUGE_VAL;
      for (int k = 0; k < kPathHueSamples; ++k)
        smallest =
          std::min(smallest, MaxSRGBChroma(L, PathHue(static_cast<double>(k) / (kPathHueSamples - 1))));
      Chroma[i] = kPerceptualChromaFraction * smallest;
    }
    // 2. Lightness: r is the CIEDE2000 arc length along L* (from black) as a fraction of the
    // whole, the length being a weighted mean of the grey's (chroma 0) and of the path's colours'
    // (chroma C(L), averaged over the hues).
    std::vector<double> s(kLightnessArcSteps + 1, 0.0);
    for (int i = 1; i <= kLightnessArcSteps; ++i)
    {
      const double La = kPerceptualLightnessMax * (i - 1) / kLightnessArcSteps;
      const double Lb = kPerceptualLightnessMax * i / kLightnessArcSteps;
      double sum = 0.0;
      for (int k = 0; k < kLightnessHueSamples; ++k)
      {
        const double t = static_cast<double>(k) / (kLightnessHueSamples - 1);
        sum += CIEDE2000(PathColor(La, t), PathColor(Lb, t));
      }
      const double grey = CIEDE2000({ { La, 0.0, 0.0 } }, { { Lb, 0.0, 0.0 } });
      s[i] = s[i - 1] + kGreyWeight * grey + (1.0 - kGreyWeight) * sum / kLightnessHueSamples;
    }
    Lightness = InvertArcLength(s, kLightnessTableSize);
    for (double & L : Lightness)
      L *= kPerceptualLightnessMax;
    // 3. Hue: at each of kHueLevels reference greys, d is the CIEDE2000 arc length along the
    // path at that lightness and chroma, as a fraction of the whole.
    Parameter.resize(kHueLevels);
    for (int level = 0; level < kHueLevels; ++level)
    {
      const double L = Read(Lightness, static_cast<double>(level) / (kHueLevels - 1));
      std::vector<double> a(kHueArcSteps + 1, 0.0);
      for (int i = 1; i <= kHueArcSteps; ++i)
      {
        a[i] = a[i - 1] + CIEDE2000(PathColor(L, static_cast<double>(i - 1) / kHueArcSteps),
                                    PathColor(L, static_cast<double>(i) / kHueArcSteps));
      }
      Parameter[level] = InvertArcLength(a, kHueTableSize);
    }
  }
};

const Tables &
TheTables()
{
  static const Tables tables; // thread-safe initialisation (C++11)
  return tables;
}

/** Path parameter t of (r, d): bilinear in the reference grey's levels and d. */
double
PathParameter(const Tables & tables, double r, double d)
{
  const double x = r * (kHueLevels - 1);
  const int i = std::min(static_cast<int>(x), kHueLevels - 2);
  const double f = x - i;
  const double t0 = Read(tables.Parameter[i], d), t1 = Read(tables.Parameter[i + 1], d);
  return t0 + f * (t1 - t0);
}
} // namespace

double
PerceptualLightness(double referenceGrey)
{
  return Read(TheTables().Lightness, Clamp01(referenceGrey));
}

double
PerceptualChroma(double lightness)
{
  return TheTables().ChromaAt(std::isnan(lightness) ? 0.0 : lightness);
}

double
PerceptualHueDegrees(double referenceGrey, double dependentGrey)
{
  return PathHue(PathParameter(TheTables(), Clamp01(referenceGrey), Clamp01(dependentGrey)));
}

LabColorType
PerceptualFusionLab(double referenceGrey, double dependentGrey, bool dependentDefined, double saturation)
{
  const Tables & tables = TheTables();
  const double r = Clamp01(referenceGrey);
  const double L = Read(tables.Lightness, r);
  const double s = dependentDefined ? Clamp01(saturation) : 0.0;
  if (s == 0.0)
    return { { L, 0.0, 0.0 } };
  const double C = s * tables.ChromaAt(L);
  const double h = PathHue(PathParameter(tables, r, Clamp01(dependentGrey))) * kPi / 180.0;
  return { { L, C * std::cos(h), C * std::sin(h) } };
}

RGBColorType
PerceptualFusionColor(double referenceGrey, double dependentGrey, bool dependentDefined, double saturation)
{
  const LabColorType lab = PerceptualFusionLab(referenceGrey, dependentGrey, dependentDefined, saturation);
  if (lab[1] == 0.0 && lab[2] == 0.0)
  {
    // The grey of that lightness, its three components equal (the matrices would leave them
    // unequal in the last bits).
    const double grey = SRGBEncode(LightnessToLuminance(lab[0]));
    return { { grey, grey, grey } };
  }
  return LabToSRGB(lab);
}

} // namespace depvr
