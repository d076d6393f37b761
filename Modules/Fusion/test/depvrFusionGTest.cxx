#include "depvrHSVFusionImageFilter.h"
#include "depvrPerceptualColorMap.h"
#include "depvrPerceptualFusionImageFilter.h"
#include "depvrPictures.h"
#include "depvrWeightedFusionImageFilter.h"
#include "gtest/gtest.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace depvr;

namespace
{
RGBAImageType::Pointer
Constant(float r, float g, float b, float a)
{
  auto image = RGBAImageType::New();
  RGBAImageType::RegionType region;
  RGBAImageType::SizeType size{ { 3, 2 } };
  region.SetSize(size);
  image->SetRegions(region);
  image->Allocate();
  itk::RGBAPixel<float> p;
  p[0] = r, p[1] = g, p[2] = b, p[3] = a;
  image->FillBuffer(p);
  return image;
}

void
ExpectColor(const std::array<double, 3> & c, double r, double g, double b)
{
  EXPECT_NEAR(c[0], r, 1e-12);
  EXPECT_NEAR(c[1], g, 1e-12);
  EXPECT_NEAR(c[2], b, 1e-12);
}
} // namespace

// The 2D fusion colour table of thesis 5.2.3: hue 240 (blue) for dependent 0, 120 (green) for
// 0.5, 0 (red) for 1; value from the reference; saturation 0 where the dependent is undefined.
TEST(HSVFusionColor, DependentGreyLevelRunsFromBlueThroughGreenToRed)
{
  ExpectColor(HSVFusionColor(1.0, 0.0, true, 1.0), 0, 0, 1);
  ExpectColor(HSVFusionColor(1.0, 0.5, true, 1.0), 0, 1, 0);
  ExpectColor(HSVFusionColor(1.0, 1.0, true, 1.0), 1, 0, 0);
  ExpectColor(HSVFusionColor(1.0, 0.25, true, 1.0), 0, 1, 1); // hue 180: cyan
  ExpectColor(HSVFusionColor(1.0, 0.75, true, 1.0), 1, 1, 0); // hue 60: yellow
}

// The textbook conversion with std::fmod, written out independently: HSVToRGB's shortcuts
// around fmod must give the same bits at every hue, also outside [0, 360).
TEST(HSVToRGB, EqualsTheConversionWithFmodBitForBit)
{
  auto reference = [](double hue, double s, double v) {
    double h = std::fmod(hue, 360.0);
    h = h < 0.0 ? h + 360.0 : h;
    const double c = v * s, hp = h / 60.0;
    const double x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
    const int sector = static_cast<int>(hp) % 6;
    const double rgb[6][3] = { { c, x, 0 }, { x, c, 0 }, { 0, c, x }, { 0, x, c }, { x, 0, c }, { c, 0, x } };
    const double m = v - c;
    return std::array<double, 3>{ { rgb[sector][0] + m, rgb[sector][1] + m, rgb[sector][2] + m } };
  };
  std::vector<double> hues = { 0.0, -0.0, 120.0, 240.0, 359.99999999999994, 360.0, -1e-300, 720.5, -725.25, 1e10 };
  for (int i = 0; i <= 100000; ++i)
  {
    hues.push_back(240.0 * (1.0 - i / 100000.0)); // the fused hues
    hues.push_back(-400.0 + 1200.0 * i / 100000.0);
  }
  for (double hue : hues)
  {
    for (const double s : { 0.0, 0.37, 1.0 })
    {
      const auto got = HSVToRGB(hue, s, 0.83);
      const auto want = reference(hue, s, 0.83);
      for (int k = 0; k < 3; ++k)
      {
        ASSERT_EQ(std::memcmp(&got[k], &want[k], sizeof(double)), 0) << "hue " << hue << " channel " << k;
      }
    }
  }
}

// Where the saturation is 0 (dependent undefined, or a saturation of 0) the fusion skips the
// conversion: every result has the bits of converting at the fusion's own value, hue and
// saturation, grey or not, NaN, -0 and out-of-range inputs among them.
TEST(HSVFusionColor, GreyPixelsSkipTheConversionWithTheSameBits)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto clamp01 = [](double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }; // NaN passes
  for (double value : { 0.0, -0.0, 1e-300, 0.2, 0.5, 0.83, 1.0, 1.7, -0.3, nan })
    for (double grey : { 0.0, 0.3, 0.5, 1.0, 2.0, -1.0, nan })
      for (int defined = 0; defined < 2; ++defined)
        for (double saturation : { 0.0, -0.0, -0.5, 0.7, 1.0, nan })
        {
          const double v = std::isnan(value) ? 0.0 : clamp01(value);
          const double g = std::isnan(grey) ? 0.0 : clamp01(grey);
          const auto got = HSVFusionColor(value, grey, defined != 0, saturation);
          const auto want = HSVToRGB(240.0 * (1.0 - g), defined ? clamp01(saturation) : 0.0, v);
          for (int k = 0; k < 3; ++k)
          {
            ASSERT_EQ(std::memcmp(&got[k], &want[k], sizeof(double)), 0)
              << value << " " << grey << " " << defined << " " << saturation << " " << k;
          }
        }
}

TEST(HSVFusionColor, ValueIsTheReferenceGreyAndSaturationIsTheUsers)
{
  ExpectColor(HSVFusionColor(0.4, 1.0, true, 1.0), 0.4, 0, 0);
  // S = 0.5, V = 0.8, hue 0: (V, V(1-S), V(1-S)).
  ExpectColor(HSVFusionColor(0.8, 1.0, true, 0.5), 0.8, 0.4, 0.4);
}

TEST(HSVFusionColor, UndefinedDependentLeavesTheReferenceGrey)
{
  ExpectColor(HSVFusionColor(0.6, 0.9, false, 1.0), 0.6, 0.6, 0.6);
}

TEST(HSVFusionImageFilter, UsesReferenceLuminanceOverBackgroundAndDependentOpacity)
{
  auto fusion = HSVFusionImageFilter::New();
  // Reference: premultiplied grey 0.3 with alpha 0.5 over a background of 0.4: V = 0.3 + 0.2.
  fusion->SetReferenceImage(Constant(0.3f, 0.3f, 0.3f, 0.5f));
  // Dependent: premultiplied white at alpha 0.5: grey level 0.5 -> green.
  fusion->SetDependentImage(Constant(0.5f, 0.5f, 0.5f, 0.5f));
  fusion->SetBackground({ { 0.4, 0.4, 0.4 } });
  fusion->Update();
  RGBImageType::IndexType idx{ { 1, 1 } };
  const auto p = fusion->GetOutput()->GetPixel(idx);
  EXPECT_NEAR(p[0], 0.0, 1e-6);
  EXPECT_NEAR(p[1], 0.5, 1e-6);
  EXPECT_NEAR(p[2], 0.0, 1e-6);
  // No dependent: grey.
  fusion->SetDependentImage(Constant(0, 0, 0, 0));
  fusion->Update();
  const auto q = fusion->GetOutput()->GetPixel(idx);
  EXPECT_NEAR(q[0], 0.5, 1e-6);
  EXPECT_NEAR(q[2], 0.5, 1e-6);
}

TEST(WeightedFusionImageFilter, BlendsBothImagesAndCompositesTheBlendOverTheBackground)
{
  auto fusion = WeightedFusionImageFilter::New();
  fusion->SetReferenceImage(Constant(0.2f, 0.1f, 0.0f, 0.5f));
  fusion->SetDependentImage(Constant(0.5f, 0.0f, 0.0f, 0.5f));
  fusion->SetBackground({ { 0.0, 0.4, 0.2 } });
  fusion->SetReferenceWeight(0.25);
  fusion->SetDependentWeight(1.0);
  fusion->Update();
  RGBImageType::IndexType idx{ { 0, 0 } };
  const auto p = fusion->GetOutput()->GetPixel(idx);
  // Blend alpha 0.25 * 0.5 + 1 * 0.5 = 0.625: the background shows through 0.375 of it.
  EXPECT_NEAR(p[0], 0.25 * 0.2 + 0.5, 1e-6);
  EXPECT_NEAR(p[1], 0.25 * 0.1 + 0.375 * 0.4, 1e-6);
  EXPECT_NEAR(p[2], 0.375 * 0.2, 1e-6);
  // Nothing in either image: the background itself, for any weights (it was scaled by WR + WD).
  fusion->SetReferenceImage(Constant(0, 0, 0, 0));
  fusion->SetDependentImage(Constant(0, 0, 0, 0));
  fusion->Update();
  const auto q = fusion->GetOutput()->GetPixel(idx);
  EXPECT_NEAR(q[1], 0.4, 1e-6);
  EXPECT_NEAR(q[2], 0.2, 1e-6);
  // Blend alpha above 1: no negative background.
  fusion->SetReferenceImage(Constant(0.2f, 0.0f, 0.0f, 1.0f));
  fusion->SetDependentImage(Constant(0.1f, 0.0f, 0.0f, 1.0f));
  fusion->Update();
  const auto o = fusion->GetOutput()->GetPixel(idx);
  EXPECT_NEAR(o[0], 0.25 * 0.2 + 0.1, 1e-6);
  EXPECT_NEAR(o[1], 0.0, 1e-6);
}

namespace
{
/** A 13x7 image whose pixels all differ: premultiplied colours, opacities 0 to 1 (0 in every
 * fourth pixel, so some dependent pixels are undefined). */
RGBAImageType::Pointer
Varied(unsigned int seed)
{
  auto image = RGBAImageType::New();
  RGBAImageType::RegionType region;
  region.SetSize({ { 13, 7 } });
  image->SetRegions(region);
  image->Allocate();
  unsigned int state = seed;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) / 16777216.0f;
  };
  for (unsigned int i = 0; i < 13 * 7; ++i)
  {
    itk::RGBAPixel<float> & p = image->GetBufferPointer()[i];
    const float a = i % 4 == 0 ? 0.0f : next();
    p[0] = a * next(), p[1] = a * next(), p[2] = a * next(), p[3] = a;
  }
  return image;
}

/** A 13x7 picture whose components cycle through values a renderer never writes (NaN, infinite,
 * negative, above 1, -0) and some it does, with strides that mix them across pixels and lanes. */
RGBAImageType::Pointer
Unusual(unsigned int stride)
{
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = { std::nanf(""), inf, -inf, -0.5f, -0.0f, 0.0f, 0.3f, 1.0f, 1.7f, 0.8f, 0.05f };
  constexpr unsigned int count = sizeof(values) / sizeof(values[0]);
  auto image = RGBAImageType::New();
  RGBAImageType::RegionType region;
  region.SetSize({ { 13, 7 } });
  image->SetRegions(region);
  image->Allocate();
  for (unsigned int i = 0; i < 13 * 7; ++i)
  {
    itk::RGBAPixel<float> & p = image->GetBufferPointer()[i];
    for (unsigned int k = 0; k < 4; ++k)
    {
      p[k] = values[(i * stride + k * 3 + i / count) % count];
    }
  }
  return image;
}

/** Runs `fusion` on the pair and background over a sub-region, in three work units (the rows
 * start inside the images), and calls check(reference pixel, dependent pixel, fused pixel, index)
 * for each of its pixels. */
template <class Check>
void
FuseSubRegion(FusionImageFilter * fusion, const RGBAImageType * reference, const RGBAImageType * dependent,
              const std::array<double, 3> & background, Check check)
{
  const RGBImageType::RegionType subRegion({ { 2, 1 } }, { { 9, 5 } });
  fusion->SetReferenceImage(reference);
  fusion->SetDependentImage(dependent);
  fusion->SetBackground(background);
  fusion->SetNumberOfWorkUnits(3);
  fusion->GetOutput()->SetRequestedRegion(subRegion);
  fusion->Update();
  ASSERT_EQ(fusion->GetOutput()->GetBufferedRegion(), subRegion);
  using Iterator = itk::ImageRegionConstIteratorWithIndex<RGBImageType>;
  for (Iterator it(fusion->GetOutput(), subRegion); !it.IsAtEnd(); ++it)
  {
    check(reference->GetPixel(it.GetIndex()), dependent->GetPixel(it.GetIndex()), it.Get(), it.GetIndex());
  }
}
} // namespace

TEST(HSVFusionImageFilter, FusesEachPixelOfARequestedSubRegionAsTheColourTable)
{
  auto fusion = HSVFusionImageFilter::New();
  fusion->SetSaturation(0.7);
  const std::array<double, 3> background{ { 0.1, 0.25, 0.6 } };
  FuseSubRegion(fusion, Varied(1), Varied(2), background, [&](auto r, auto d, auto fused, auto index) {
    const double t = 1.0 - r[3];
    const auto want =
      HSVFusionColor(Luminance(r[0] + t * background[0], r[1] + t * background[1], r[2] + t * background[2]),
                     Luminance(d[0], d[1], d[2]), d[3] > 0.0f, 0.7);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(fused[k], static_cast<float>(want[k])) << index << " channel " << k;
    }
  });
}

TEST(HSVFusionImageFilter, FusesNaNInfiniteAndOutOfRangePixelsAsTheColourTable)
{
  // Rows of nine pixels from the third column: two groups of four and one pixel apart. Two
  // pixels have the value -0 over a black background (-0 + (1 - 1.7) 0 is -0).
  auto reference = Unusual(5);
  const float negativeZero[4] = { -0.0f, -0.0f, -0.0f, 1.7f };
  for (const itk::Index<2> & at : { itk::Index<2>{ { 3, 2 } }, itk::Index<2>{ { 10, 4 } } })
  {
    reference->SetPixel(at, itk::RGBAPixel<float>(negativeZero));
  }
  for (const std::array<double, 3> & background : { std::array<double, 3>{ { 0.2, 0.0, 1.0 } },
                                                    std::array<double, 3>{ { 0.0, 0.0, 0.0 } } })
  {
    for (const double saturation : { 0.0, -0.0, 0.4, 1.0, std::nan("") })
    {
      auto fusion = HSVFusionImageFilter::New();
      fusion->SetSaturation(saturation);
      const double s = fusion->GetSaturation();
      FuseSubRegion(fusion, reference, Unusual(7), background, [&](auto r, auto d, auto fused, auto index) {
        const double t = 1.0 - r[3];
        const double value =
          Luminance(r[0] + t * background[0], r[1] + t * background[1], r[2] + t * background[2]);
        const auto want = HSVFusionColor(value, Luminance(d[0], d[1], d[2]), d[3] > 0.0f, s);
        for (int k = 0; k < 3; ++k)
        {
          const float expected = static_cast<float>(want[k]);
          EXPECT_EQ(std::memcmp(&fused[k], &expected, sizeof(float)), 0)
            << index << " channel " << k << ": " << fused[k] << " against " << expected << " (saturation "
            << s << ")";
        }
      });
    }
  }
}

// The perceptual filter reads its inputs as the HSV filter does: r = luminance of the reference
// over the background, d = luminance of the premultiplied dependent, defined where its opacity > 0.
TEST(PerceptualFusionImageFilter, UsesReferenceLuminanceOverBackgroundAndDependentOpacity)
{
  auto fusion = PerceptualFusionImageFilter::New();
  fusion->SetReferenceImage(Constant(0.3f, 0.3f, 0.3f, 0.5f)); // r = 0.3 + 0.5 * 0.4
  fusion->SetDependentImage(Constant(0.5f, 0.5f, 0.5f, 0.5f)); // d = 0.5
  fusion->SetBackground({ { 0.4, 0.4, 0.4 } });
  fusion->Update();
  RGBImageType::IndexType idx{ { 2, 1 } };
  const auto p = fusion->GetOutput()->GetPixel(idx);
  const auto want = PerceptualFusionColor(0.5, 0.5, true, 1.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(p[k], want[k], 1e-6);
  // No dependent: the grey of lightness L(0.5), in sRGB-encoded values.
  fusion->SetDependentImage(Constant(0.2f, 0.2f, 0.2f, 0.0f));
  fusion->Update();
  const auto q = fusion->GetOutput()->GetPixel(idx);
  const double grey = SRGBEncode(LightnessToLuminance(PerceptualLightness(0.5)));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(q[k], grey, 1e-6);
}

TEST(PerceptualFusionImageFilter, FusesEachPixelOfARequestedSubRegionAsTheColourMap)
{
  for (const auto & inputs : { std::make_pair(Varied(5), Varied(6)), std::make_pair(Unusual(5), Unusual(7)) })
  {
    auto fusion = PerceptualFusionImageFilter::New();
    fusion->SetSaturation(0.7);
    const std::array<double, 3> background{ { 0.1, 0.25, 0.6 } };
    FuseSubRegion(fusion, inputs.first, inputs.second, background, [&](auto r, auto d, auto fused, auto index) {
      const double t = 1.0 - r[3];
      const auto want = PerceptualFusionColor(
        Luminance(r[0] + t * background[0], r[1] + t * background[1], r[2] + t * background[2]),
        Luminance(d[0], d[1], d[2]), d[3] > 0.0f, 0.7);
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(fused[k], static_cast<float>(std::min(1.0, std::max(0.0, want[k])))) << index << " channel " << k;
      }
    });
  }
}

TEST(WeightedFusionImageFilter, BlendsEachPixelOfARequestedSubRegion)
{
  auto fusion = WeightedFusionImageFilter::New();
  fusion->SetReferenceWeight(0.8);
  fusion->SetDependentWeight(0.6);
  const std::array<double, 3> background{ { 0.5, 0.0, 0.3 } };
  FuseSubRegion(fusion, Varied(3), Varied(4), background, [&](auto r, auto d, auto fused, auto index) {
    const double alpha = 0.8 * r[3] + 0.6 * d[3];
    for (int k = 0; k < 3; ++k)
    {
      const double blend = 0.8 * r[k] + 0.6 * d[k] + std::max(0.0, 1.0 - alpha) * background[k];
      EXPECT_EQ(fused[k], static_cast<float>(std::min(1.0, blend))) << index << " channel " << k;
    }
  });
}

TEST(Pictures, MapLinearToBytesByRoundingWithoutGamma)
{
  EXPECT_EQ(ToByte(0.0), 0);
  EXPECT_EQ(ToByte(1.0), 255);
  EXPECT_EQ(ToByte(0.5), 128); // 127.5 rounds up
  EXPECT_EQ(ToByte(0.2), 51);
  EXPECT_EQ(ToByte(-3.0), 0);
  EXPECT_EQ(ToByte(7.0), 255);
  auto rgb = CompositeOverBackground(Constant(0.1f, 0.2f, 0.3f, 0.5f), { { 1.0, 0.0, 0.5 } });
  RGBImageType::IndexType idx{ { 2, 1 } };
  const auto p = rgb->GetPixel(idx);
  EXPECT_NEAR(p[0], 0.6, 1e-6);
  EXPECT_NEAR(p[1], 0.2, 1e-6);
  EXPECT_NEAR(p[2], 0.55, 1e-6);
}
