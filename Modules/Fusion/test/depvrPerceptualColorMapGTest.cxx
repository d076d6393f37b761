// The perceptual fusion map (issue: a fusion colour map whose two channels can be read apart):
// its definition checked point by point, and the issue's bounds measured by the test's own
// implementation (depvrIndependentColor.h) on the 101 x 101 grid.
#include "depvrColorMapMetrics.h"
#include "depvrFusionColorMap.h"
#include "depvrHSVFusionImageFilter.h"
#include "depvrIndependentColor.h"
#include "depvrPerceptualColorMap.h"
#include "gtest/gtest.h"

#include <cmath>
#include <limits>

using namespace depvr;

namespace
{
double
Chroma(const LabColorType & lab)
{
  return std::hypot(lab[1], lab[2]);
}

colortest::Triple
Perceptual(double r, double d)
{
  const auto c = PerceptualFusionColor(r, d, true, 1.0);
  return { { c[0], c[1], c[2] } };
}

colortest::Triple
HSV(double r, double d)
{
  const auto c = HSVFusionColor(r, d, true, 1.0);
  return { { c[0], c[1], c[2] } };
}
} // namespace

// Lightness from the reference only: every dependent value (and none) gives L(r), exactly up to
// the conversions' rounding (before the 8-bit rounding the metrics include).
TEST(PerceptualColorMap, LightnessComesFromTheReferenceOnly)
{
  for (int i = 0; i <= 50; ++i)
  {
    const double r = i / 50.0;
    const double L = PerceptualLightness(r);
    for (int j = 0; j <= 50; ++j)
    {
      EXPECT_NEAR(SRGBToLab(PerceptualFusionColor(r, j / 50.0, true, 1.0))[0], L, 1e-9) << r << " " << j;
      EXPECT_NEAR(SRGBToLab(PerceptualFusionColor(r, j / 50.0, true, 0.4))[0], L, 1e-9);
    }
    EXPECT_NEAR(SRGBToLab(PerceptualFusionColor(r, 0.3, false, 1.0))[0], L, 1e-9);
  }
}

TEST(PerceptualColorMap, LightnessRisesFromBlackToItsMaximum)
{
  EXPECT_EQ(PerceptualLightness(0.0), 0.0);
  EXPECT_DOUBLE_EQ(PerceptualLightness(1.0), kPerceptualLightnessMax);
  double previous = -1.0;
  for (int i = 0; i <= 1000; ++i)
  {
    const double L = PerceptualLightness(i / 1000.0);
    EXPECT_GT(L, previous);
    previous = L;
  }
  // Black stays black whatever the dependent: chroma 0 at L* = 0.
  for (double d : { 0.0, 0.5, 1.0 })
  {
    const auto c = PerceptualFusionColor(0.0, d, true, 1.0);
    for (double x : c)
      EXPECT_NEAR(x, 0.0, 1e-12);
  }
}

// The undefined dependent is the grey of the same lightness: three equal components.
TEST(PerceptualColorMap, UndefinedDependentIsTheGreyOfTheSameLightness)
{
  for (double r : { 0.0, 0.05, 0.3, 0.77, 1.0 })
  {
    const auto c = PerceptualFusionColor(r, 0.8, false, 1.0);
    EXPECT_EQ(c[0], c[1]);
    EXPECT_EQ(c[1], c[2]);
    EXPECT_NEAR(c[0], SRGBEncode(LightnessToLuminance(PerceptualLightness(r))), 1e-15);
    // Saturation 0 is the same grey.
    const auto s = PerceptualFusionColor(r, 0.8, true, 0.0);
    EXPECT_EQ(s[0], c[0]);
  }
}

// The dependent moves along a hue path of constant chroma: 285 deg (blue) at d = 0, decreasing
// through green to 35 deg (red) at d = 1, monotonically; the chroma is saturation x C(L).
TEST(PerceptualColorMap, DependentRunsFromBlueThroughGreenToRedAtConstantChroma)
{
  for (double r : { 0.2, 0.5, 0.8, 1.0 })
  {
    EXPECT_NEAR(PerceptualHueDegrees(r, 0.0), kPerceptualHueLowDegrees, 1e-9);
    EXPECT_NEAR(PerceptualHueDegrees(r, 1.0), kPerceptualHueHighDegrees, 1e-9);
    const double C = PerceptualChroma(PerceptualLightness(r));
    EXPECT_GT(C, 10.0) << r;
    double previous = kPerceptualHueLowDegrees + 1e-6;
    for (int j = 0; j <= 200; ++j)
    {
      const double d = j / 200.0;
      const double h = PerceptualHueDegrees(r, d);
      EXPECT_LT(h, previous) << r << " " << d; // the path never crosses 0 deg: 285 -> 35
      previous = h;
      const auto lab = PerceptualFusionLab(r, d, true, 1.0);
      EXPECT_NEAR(Chroma(lab), C, 1e-9);
      EXPECT_NEAR(std::atan2(lab[2], lab[1]) * 180.0 / 3.14159265358979323846, h > 180.0 ? h - 360.0 : h,
                  1e-9);
      EXPECT_NEAR(Chroma(PerceptualFusionLab(r, d, true, 0.25)), 0.25 * C, 1e-9);
    }
    // Green in the middle: CIELAB hue between 130 and 180 deg.
    EXPECT_GT(PerceptualHueDegrees(r, 0.5), 130.0);
    EXPECT_LT(PerceptualHueDegrees(r, 0.5), 180.0);
  }
}

// The chroma keeps every hue of the path inside sRGB at every lightness used (with the 5% margin),
// so no colour of a fine grid needs clipping.
TEST(PerceptualColorMap, EveryColourIsInsideSRGB)
{
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 100; ++j)
    {
      const auto c = PerceptualFusionColor(i / 400.0, j / 100.0, true, 1.0);
      for (double x : c)
      {
        EXPECT_GE(x, 0.0) << i << " " << j;
        EXPECT_LE(x, 1.0) << i << " " << j;
      }
    }
  for (double L = 1.0; L < kPerceptualLightnessMax; L += 1.0)
    for (double h = 35.0; h <= 285.0; h += 5.0)
      EXPECT_LE(PerceptualChroma(L), kPerceptualChromaFraction * MaxSRGBChroma(L, h) + 1e-6) << L << " " << h;
}

// Inputs are read as HSV fusion reads them: clamped to [0,1], NaN as 0.
TEST(PerceptualColorMap, ClampsItsInputsAsHSVFusionDoes)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto same = [](const RGBColorType & a, const RGBColorType & b)
  {
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(a[k], b[k]);
  };
  same(PerceptualFusionColor(nan, 0.5, true, 1.0), PerceptualFusionColor(0.0, 0.5, true, 1.0));
  same(PerceptualFusionColor(1.7, nan, true, 1.0), PerceptualFusionColor(1.0, 0.0, true, 1.0));
  same(PerceptualFusionColor(-2.0, inf, true, 1.0), PerceptualFusionColor(0.0, 1.0, true, 1.0));
  same(PerceptualFusionColor(0.6, -inf, true, 3.0), PerceptualFusionColor(0.6, 0.0, true, 1.0));
  same(PerceptualFusionColor(0.6, 0.4, true, nan), PerceptualFusionColor(0.6, 0.4, false, 1.0));
  same(PerceptualFusionColor(0.6, 0.4, true, -0.5), PerceptualFusionColor(0.6, 0.4, false, 1.0));
}

TEST(FusionColor, DispatchesToTheChosenMap)
{
  for (double r : { 0.0, 0.4, 1.0 })
    for (double d : { 0.0, 0.6 })
      for (bool defined : { false, true })
      {
        const auto h = FusionColor(FusionColorMapEnums::ColorMap::HSV, r, d, defined, 0.7);
        const auto p = FusionColor(FusionColorMapEnums::ColorMap::Perceptual, r, d, defined, 0.7);
        const auto hw = HSVFusionColor(r, d, defined, 0.7);
        const auto pw = PerceptualFusionColor(r, d, defined, 0.7);
        for (int k = 0; k < 3; ++k)
        {
          EXPECT_EQ(h[k], hw[k]);
          EXPECT_EQ(p[k], pw[k]);
        }
      }
  EXPECT_EQ(ToString(FusionColorMapEnums::ColorMap::Perceptual), "perceptual");
  EXPECT_EQ(ToString(FusionColorMapEnums::ColorMap::HSV), "hsv");
}

// The issue's bounds, measured by the test's own conversions and CIEDE2000 on the 8-bit colours
// read as sRGB: L* leak <= 2, CV of CIEDE2000 of steps of 0.1 in d (r in [0.2, 1]) and in r
// (every d) <= 0.15, nothing clipped by more than 1/255.
TEST(PerceptualColorMap, MeetsTheIssuesBoundsMeasuredIndependently)
{
  const colortest::Figures f = colortest::Measure(Perceptual);
  EXPECT_LE(f.LightnessLeak, 2.0);
  EXPECT_LE(f.DependentCV, 0.15);
  EXPECT_LE(f.ReferenceCV, 0.15);
  EXPECT_LE(f.Clip, 1.0 / 255.0);
  // Colour-blind check: d = 0 and d = 1 stay far apart for simulated dichromats (10 CIEDE2000 is
  // several times a just noticeable difference).
  EXPECT_GE(f.DeuteranopeEndpoints, 10.0);
  EXPECT_GE(f.ProtanopeEndpoints, 10.0);
}

// The same measurement of HSV fusion gives the figures the issue quotes (CV 0.56 for d steps,
// 0.52 for r steps) and the lightness leak the perceptual map removes.
TEST(PerceptualColorMap, HSVFusionFailsTheBoundsAsTheIssueMeasured)
{
  const colortest::Figures f = colortest::Measure(HSV);
  EXPECT_NEAR(f.DependentCV, 0.56, 0.01);
  EXPECT_NEAR(f.ReferenceCV, 0.52, 0.01);
  EXPECT_GT(f.LightnessLeak, 60.0); // 64.8: sRGB blue at L* 32.3, yellow at 97.1
}

// The library's metrics (what depvr colormap-metrics prints) agree with the independent ones.
TEST(ColorMapMetrics, AgreeWithTheTestsIndependentMeasurement)
{
  for (const auto map : { FusionColorMapEnums::ColorMap::HSV, FusionColorMapEnums::ColorMap::Perceptual })
  {
    const ColorMapMetrics m = MeasureFusionColorMap([map](double r, double d, bool defined)
                                                    { return FusionColor(map, r, d, defined, 1.0); });
    const colortest::Figures f = colortest::Measure(
      [map](double r, double d)
      {
        const auto c = FusionColor(map, r, d, true, 1.0);
        return colortest::Triple{ { c[0], c[1], c[2] } };
      });
    EXPECT_NEAR(m.LightnessLeak, f.LightnessLeak, 0.01) << map;
    EXPECT_NEAR(m.DependentStepCV, f.DependentCV, 1e-3) << map;
    EXPECT_NEAR(m.ReferenceStepCV, f.ReferenceCV, 1e-3) << map;
    EXPECT_NEAR(m.MaxClip, f.Clip, 1e-9) << map;
    EXPECT_NEAR(m.DeuteranopiaEndpoints, f.DeuteranopeEndpoints, 0.01) << map;
    EXPECT_NEAR(m.ProtanopiaEndpoints, f.ProtanopeEndpoints, 0.01) << map;
  }
}

// The grey of the undefined dependent is evenly spaced too (the lightness spacing weighs it in).
TEST(ColorMapMetrics, PerceptualGreyIsEvenlySpacedAndHSVGreyIsNot)
{
  const auto perceptual = MeasureFusionColorMap([](double r, double d, bool defined)
                                                { return PerceptualFusionColor(r, d, defined, 1.0); });
  const auto hsv = MeasureFusionColorMap([](double r, double d, bool defined)
                                         { return HSVFusionColor(r, d, defined, 1.0); });
  // The undefined grey, independently: CIEDE2000 of steps of 0.1 in r.
  std::vector<double> steps;
  for (int i = 0; i + 10 <= 100; ++i)
  {
    auto grey = [](double r)
    {
      const double g = colortest::EightBit(PerceptualFusionColor(r, 0.0, false, 1.0)[0]);
      return colortest::EncodedToLab({ { g, g, g } });
    };
    steps.push_back(colortest::DeltaE2000(grey(i / 100.0), grey((i + 10) / 100.0)));
  }
  EXPECT_NEAR(perceptual.GreyStepCV, colortest::CoefficientOfVariation(steps), 1e-3);
  EXPECT_LE(perceptual.GreyStepCV, 0.15);
  EXPECT_GT(hsv.GreyStepCV, perceptual.GreyStepCV);
}

// Why there is no weighted fusion with the lightness from the reference (docs/conventions.md): the
// weighted blend of a grey reference r and a dependent colour, its L* replaced by L(r) (hue and
// chroma kept, the chroma limited to the gamut), keeps the L* leak and the clip within the bounds
// for any colours, but its spacing is the dependent colour function's: an HSV rainbow fails both
// CVs, the perceptual map's own colours pass at weights 0.5,0.5 and fail the r steps at 0,1.
TEST(PerceptualColorMap, WeightedBlendWithTheReferencesLightnessIsNotWithinTheBounds)
{
  auto blend = [](double r, const RGBColorType & dependent, double wr, double wd)
  {
    RGBColorType b;
    for (int k = 0; k < 3; ++k)
      b[k] = std::min(1.0, wr * r + wd * dependent[k]);
    LabColorType lab = SRGBToLab(b);
    const double L = PerceptualLightness(r), C = std::hypot(lab[1], lab[2]);
    const double largest = MaxSRGBChroma(L, std::atan2(lab[2], lab[1]) * 180.0 / 3.14159265358979323846);
    if (C > largest)
    {
      lab[1] *= largest / C;
      lab[2] *= largest / C;
    }
    lab[0] = L;
    const auto c = LabToSRGB(lab);
    return colortest::Triple{ { c[0], c[1], c[2] } };
  };
  const auto rainbow = colortest::Measure(
    [&](double r, double d) { return blend(r, HSVToRGB(240.0 * (1.0 - d), 1.0, 1.0), 0.5, 0.5); });
  EXPECT_LE(rainbow.LightnessLeak, 2.0);
  EXPECT_LE(rainbow.Clip, 1.0 / 255.0);
  EXPECT_GT(rainbow.DependentCV, 0.4);
  EXPECT_GT(rainbow.ReferenceCV, 0.3);
  const auto own = colortest::Measure(
    [&](double r, double d) { return blend(r, PerceptualFusionColor(1.0, d, true, 1.0), 0.5, 0.5); });
  EXPECT_LE(own.DependentCV, 0.15);
  EXPECT_LE(own.ReferenceCV, 0.15);
  const auto alone = colortest::Measure(
    [&](double r, double d) { return blend(r, PerceptualFusionColor(1.0, d, true, 1.0), 0.0, 1.0); });
  EXPECT_GT(alone.ReferenceCV, 0.2);
}
