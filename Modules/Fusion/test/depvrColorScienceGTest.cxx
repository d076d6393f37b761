// The colour science under the perceptual fusion map and its metrics: conversions against
// published values, CIEDE2000 against Sharma et al.'s test pairs, the Machado matrices.
#include "depvrColorScience.h"
#include "depvrIndependentColor.h"
#include "depvrSharmaCIEDE2000TestData.h"
#include "gtest/gtest.h"

#include <cmath>

using namespace depvr;

TEST(CIEDE2000, ReproducesSharmaWuDalalTestPairs)
{
  for (const auto & pair : colortest::kSharmaPairs)
  {
    const LabColorType x{ { pair.Lab1[0], pair.Lab1[1], pair.Lab1[2] } };
    const LabColorType y{ { pair.Lab2[0], pair.Lab2[1], pair.Lab2[2] } };
    // The table gives four decimals; the formula is symmetric in its arguments.
    EXPECT_NEAR(CIEDE2000(x, y), pair.DeltaE00, 5e-5)
      << pair.Lab1[0] << " " << pair.Lab1[1] << " " << pair.Lab1[2];
    EXPECT_NEAR(CIEDE2000(y, x), pair.DeltaE00, 5e-5);
  }
}

TEST(CIEDE2000, TheTestsIndependentImplementationReproducesTheTestPairsToo)
{
  for (const auto & pair : colortest::kSharmaPairs)
  {
    const colortest::Triple x{ { pair.Lab1[0], pair.Lab1[1], pair.Lab1[2] } };
    const colortest::Triple y{ { pair.Lab2[0], pair.Lab2[1], pair.Lab2[2] } };
    EXPECT_NEAR(colortest::DeltaE2000(x, y), pair.DeltaE00, 5e-5);
    EXPECT_NEAR(colortest::DeltaE2000(y, x), pair.DeltaE00, 5e-5);
  }
}

// CIELAB of the sRGB primaries and white under D65 as published (Lindbloom's calculator; the
// library derives its matrix from the primaries' chromaticities, hence the tolerance).
TEST(ColorScience, SRGBPrimariesHaveTheirPublishedCIELABValues)
{
  auto expectLab = [](const RGBColorType & rgb, double L, double a, double b)
  {
    const auto lab = SRGBToLab(rgb);
    EXPECT_NEAR(lab[0], L, 0.01);
    EXPECT_NEAR(lab[1], a, 0.02);
    EXPECT_NEAR(lab[2], b, 0.02);
  };
  expectLab({ { 1, 0, 0 } }, 53.2408, 80.0925, 67.2032);
  expectLab({ { 0, 1, 0 } }, 87.7347, -86.1827, 83.1793);
  expectLab({ { 0, 0, 1 } }, 32.2970, 79.1875, -107.8602);
  const auto white = SRGBToLab({ { 1, 1, 1 } });
  EXPECT_NEAR(white[0], 100.0, 1e-9);
  EXPECT_NEAR(white[1], 0.0, 1e-9);
  EXPECT_NEAR(white[2], 0.0, 1e-9);
  EXPECT_EQ(SRGBToLab({ { 0, 0, 0 } })[0], 0.0);
}

TEST(ColorScience, ConversionsRoundTrip)
{
  // Not at the pieces' joint (0.04045 encoded, 0.0031308 linear), where IEC 61966-2-1's two
  // constants disagree by 3e-8.
  for (double v : { 0.0, 0.002, 0.03, 0.2, 0.5, 0.93, 1.0 })
  {
    EXPECT_NEAR(SRGBDecode(SRGBEncode(v)), v, 1e-12);
    EXPECT_NEAR(SRGBEncode(SRGBDecode(v)), v, 1e-12);
  }
  for (const RGBColorType & c : { RGBColorType{ { 0.1, 0.7, 0.3 } }, RGBColorType{ { 0.9, 0.05, 0.6 } },
                                  RGBColorType{ { 0.001, 0.002, 0.0 } } })
  {
    const auto back = LabToSRGB(SRGBToLab(c));
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(back[k], c[k], 1e-10);
  }
  for (double L : { 0.5, 8.0, 50.0, 99.0 })
  {
    const auto grey = LabToLinearRGB({ { L, 0.0, 0.0 } });
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(grey[k], LightnessToLuminance(L), 1e-12);
  }
}

// The library's and the test's conversions agree: the library derives its matrix from the
// chromaticities of IEC 61966-2-1 (white x, y = 0.3127, 0.3290), the test takes Lindbloom's
// published matrix and white (0.95047, 1, 1.08883; ASTM E308); they differ by up to 0.012 in CIELAB.
TEST(ColorScience, AgreesWithTheTestsIndependentConversion)
{
  for (double r = 0.0; r <= 1.0; r += 0.125)
    for (double g = 0.0; g <= 1.0; g += 0.25)
      for (double b = 0.0; b <= 1.0; b += 0.25)
      {
        const auto mine = SRGBToLab({ { r, g, b } });
        const auto theirs = colortest::EncodedToLab({ { r, g, b } });
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(mine[k], theirs[k], 0.02) << r << " " << g << " " << b << " " << k;
      }
}

// At the largest chroma a component touches the cube's surface; a little more leaves it.
TEST(ColorScience, MaxSRGBChromaIsOnTheGamutBoundary)
{
  for (double L : { 5.0, 20.0, 50.0, 85.0, 97.0 })
    for (double h = 0.0; h < 360.0; h += 15.0)
    {
      const double c = MaxSRGBChroma(L, h);
      const double rad = h * 3.14159265358979323846 / 180.0;
      const auto inside = LabToLinearRGB({ { L, c * std::cos(rad), c * std::sin(rad) } });
      double touch = 1.0;
      for (double x : inside)
      {
        EXPECT_GE(x, -1e-12);
        EXPECT_LE(x, 1.0 + 1e-12);
        touch = std::min(touch, std::min(std::abs(x), std::abs(1.0 - x)));
      }
      EXPECT_LT(touch, 1e-5) << L << " " << h;
      const auto outside = LabToLinearRGB({ { L, (c + 0.01) * std::cos(rad), (c + 0.01) * std::sin(rad) } });
      bool out = false;
      for (double x : outside)
        out = out || x < 0.0 || x > 1.0;
      EXPECT_TRUE(out) << L << " " << h;
    }
  EXPECT_EQ(MaxSRGBChroma(0.0, 40.0), 0.0);
  EXPECT_EQ(MaxSRGBChroma(100.0, 40.0), 0.0);
}

// Machado et al.'s matrices keep the achromatic axis (each row sums to 1 to their 6 decimals), so
// a dichromat sees greys as greys; and deuteranopes and protanopes confuse red with green.
TEST(ColorVisionDeficiency, MachadoMatricesKeepGreysAndConfuseRedWithGreen)
{
  for (auto deficiency :
       { ColorVisionEnums::Deficiency::Protanopia, ColorVisionEnums::Deficiency::Deuteranopia,
         ColorVisionEnums::Deficiency::Tritanopia })
  {
    for (const auto & row : MachadoMatrix(deficiency))
      EXPECT_NEAR(row[0] + row[1] + row[2], 1.0, 2e-6) << deficiency;
    const auto grey = SimulateColorVisionDeficiency({ { 0.5, 0.5, 0.5 } }, deficiency);
    for (double x : grey)
      EXPECT_NEAR(x, SRGBDecode(0.5), 1e-5);
  }
  for (auto deficiency :
       { ColorVisionEnums::Deficiency::Protanopia, ColorVisionEnums::Deficiency::Deuteranopia })
  {
    // An sRGB red and a green of equal luminance for the normal eye (0.2126 R = 0.7152 G, linear).
    const RGBColorType red{ { 1.0, 0.0, 0.0 } }, green{ { 0.0, SRGBEncode(0.2126 / 0.7152), 0.0 } };
    const double normal = CIEDE2000(SRGBToLab(red), SRGBToLab(green));
    const double simulated = CIEDE2000(LinearRGBToLab(SimulateColorVisionDeficiency(red, deficiency)),
                                       LinearRGBToLab(SimulateColorVisionDeficiency(green, deficiency)));
    EXPECT_GT(normal, 50.0);
    EXPECT_LT(simulated, normal / 3.0) << deficiency;
  }
  // The library simulates with the published matrices, as the test's own copy of them does.
  const RGBColorType c{ { 0.8, 0.3, 0.6 } };
  const auto mine = SimulateColorVisionDeficiency(c, ColorVisionEnums::Deficiency::Deuteranopia);
  const auto theirs = colortest::Dichromat({ { 0.8, 0.3, 0.6 } }, false);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(mine[k], theirs[k], 1e-12);
}
