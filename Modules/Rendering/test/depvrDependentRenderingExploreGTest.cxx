// Issue 6: cutting, surface search depth, comparison compositings and picking of
// DependentRenderingImageFilter, each against a formula on a synthetic volume.
#include "depvrCursorOverlay.h"
#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrTestVolumes.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"
#include <cmath>
#include <cstring>
#include <functional>

using namespace depvr;
using Filter = DependentRenderingImageFilter;
using Mode = DependentRenderingEnums::Mode;
using DepthLimit = DependentRenderingEnums::DepthLimit;
using Compositing = DependentRenderingEnums::DependentCompositing;
using namespace depvr::testing;

namespace
{
constexpr double kInf = HUGE_VAL;

/** Uniform slab filling a 4 x 20 x 4 mm domain, y from -10 to 10 mm. */
VolumeType::Pointer
Slab()
{
  return MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
}

/** A dependent that rises linearly along the rays: v = y + 20. */
VolumeType::Pointer
YRamp(unsigned ny, double dy)
{
  return MakeVolume({ 5, ny, 5 }, { 1, dy, 1 }, [](const VolumeType::PointType & p) {
    return static_cast<float>(p[1] + 20.0);
  });
}

/** First sample k >= k0 (each of weight step) at which 1 - (1 - a)^(w0 + (k - k0) step) >= threshold. */
long
SamplesToOpacity(double a, double threshold, double w0, double step)
{
  const double depth = std::log(1 - threshold) / std::log(1 - a);
  return static_cast<long>(std::max(0.0, std::ceil((depth - w0) / step - 1e-9)));
}
} // namespace

// A clip plane at y = Y0 (a clip box open on every other side): the ray's first kept sample is
// the first t_k = -10 + k step >= Y0, every kept sample stands for one step, so the slab becomes
// opaque ceil(depth / step) samples later, depth = ln(1 - threshold) / ln(1 - a).
TEST(DependentRenderingCutting, ClipBoxMovesTheTerminationPointByTheClippedLength)
{
  auto ref = Slab();
  const double a = 0.6, threshold = 0.97; // opaque after 3.83 mm
  auto tf = Ramp(0.0, a, 1.0, a);
  for (double y0 : { -6.03, -2.33, 4.71 }) // between sample positions
  {
    for (double step : { 0.1, 0.25, 0.5 })
    {
      auto f = MakeFilter(ref, nullptr, tf, nullptr, 3, 3, step);
      f->SetThreshold(threshold);
      f->SetClipBox({ { -kInf, kInf, y0, kInf, -kInf, kInf } });
      f->Update();
      const double firstKept = -10.0 + std::ceil((y0 + 10.0) / step) * step;
      const double expected = firstKept + SamplesToOpacity(a, threshold, step, step) * step;
      FloatImageType::IndexType c{ { 1, 1 } };
      const auto point = f->GetTerminationPointOutput()->GetPixel(c);
      EXPECT_NEAR(point[1], expected, 1e-4) << "y0=" << y0 << " step=" << step;
      EXPECT_NEAR(f->GetTerminationDepthOutput()->GetPixel(c), expected + 10.0, 1e-4);
      // Without the clip the wall stands at the domain's face (sample 0 weighs step / 2).
      auto g = MakeFilter(ref, nullptr, tf, nullptr, 3, 3, step);
      g->SetThreshold(threshold);
      g->Update();
      EXPECT_NEAR(g->GetTerminationPointOutput()->GetPixel(c)[1],
                  -10.0 + SamplesToOpacity(a, threshold, step / 2, step) * step, 1e-4);
    }
  }
}

// A clip box that excludes the ray's column leaves it empty; one that contains the domain changes
// no bit.
TEST(DependentRenderingCutting, ClipBoxAroundTheDomainChangesNothingAndOneBesideItRemovesAll)
{
  auto ref = Slab();
  auto dep = YRamp(41, 0.5);
  auto rtf = Ramp(0.0, 0.1, 1.0, 0.1);
  auto dtf = Ramp(0.0, 0.0, 40.0, 0.2);
  auto plain = MakeFilter(ref, dep, rtf, dtf, 4, 4, 0.5);
  plain->Update();
  auto around = MakeFilter(ref, dep, rtf, dtf, 4, 4, 0.5);
  around->SetClipBox({ { -100, 100, -100, 100, -100, 100 } });
  around->Update();
  EXPECT_TRUE(SameBits(plain->GetReferenceOutput(), around->GetReferenceOutput()));
  EXPECT_TRUE(SameBits(plain->GetDependentOutput(), around->GetDependentOutput()));
  // A box on the domain's faces keeps the samples on them: faces belong to the box. The entry
  // sample lies kFaceTolerance before the face, which dropped it.
  auto exact = MakeFilter(ref, dep, rtf, dtf, 4, 4, 0.5);
  exact->SetClipBox({ { -2, 2, -10, 10, -2, 2 } });
  exact->Update();
  EXPECT_TRUE(SameBits(plain->GetReferenceOutput(), exact->GetReferenceOutput()));
  EXPECT_TRUE(SameBits(plain->GetDependentOutput(), exact->GetDependentOutput()));
  auto beside = MakeFilter(ref, dep, rtf, dtf, 4, 4, 0.5);
  beside->SetClipBox({ { 50, 60, -kInf, kInf, -kInf, kInf } });
  beside->Update();
  for (unsigned i = 0; i < 4; ++i)
    for (unsigned j = 0; j < 4; ++j)
    {
      EXPECT_EQ(Pixel(beside->GetReferenceOutput(), i, j)[3], 0.0f);
      EXPECT_EQ(Pixel(beside->GetDependentOutput(), i, j)[3], 0.0f);
    }
}

// The cut box removes the samples inside it from both volumes: the slab's optical depth loses
// m * step, m the number of sample positions -10 + k step in the cut.
TEST(DependentRenderingCutting, CutBoxRemovesItsSamplesFromBothVolumes)
{
  auto ref = Slab();
  auto dep = MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  const double a = 0.05, b = 0.1, step = 0.5;
  auto rtf = Ramp(0.0, a, 1.0, a);
  auto dtf = Ramp(0.0, b, 1.0, b);
  const double c0 = -2.1, c1 = 3.1;
  long m = 0;
  for (long k = 0; k <= 40; ++k)
    m += (-10.0 + k * step >= c0 && -10.0 + k * step <= c1) ? 1 : 0;
  ASSERT_EQ(m, 11);
  const double path = 20.0 - m * step; // the samples' weights add up to the domain's length
  for (Mode mode : { Mode::Fused, Mode::Independent })
  {
    auto f = MakeFilter(ref, dep, rtf, dtf, 3, 3, step);
    f->SetMode(mode);
    f->SetReferenceColorRequired(true);
    f->SetThreshold(1.0);
    f->SetCutBox({ { -kInf, kInf, c0, c1, -kInf, kInf } });
    f->Update();
    EXPECT_NEAR(Pixel(f->GetReferenceOutput(), 1, 1)[3], 1 - std::pow(1 - a, path), 1e-5);
    if (mode == Mode::Independent)
    {
      EXPECT_NEAR(Pixel(f->GetDependentOutput(), 1, 1)[3], 1 - std::pow(1 - b, path), 1e-5);
    }
  }
}

TEST(DependentRenderingCutting, SinglePassAndTwoPassAgreeBitForBitWithCutting)
{
  auto ref = MakeVolume({ 17, 17, 17 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return static_cast<float>(std::sin(0.4 * p[0]) * std::cos(0.3 * p[1]) + 0.02 * p[2]);
  });
  auto dep = MakeVolume({ 17, 17, 17 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return static_cast<float>(std::exp(-0.05 * (p[0] * p[0] + p[1] * p[1] + p[2] * p[2])));
  });
  auto rtf = Ramp(0.2, 0.0, 1.0, 0.8);
  auto dtf = Ramp(0.3, 0.0, 1.0, 0.5);
  Filter::Pointer f[2];
  int i = 0;
  for (DepthLimit limit : { DepthLimit::SinglePass, DepthLimit::TwoPass })
  {
    f[i] = MakeFilter(ref, dep, rtf, dtf, 24, 24, 0.3);
    f[i]->SetDepthLimit(limit);
    f[i]->SetClipBox({ { -5, 7, -3, kInf, -kInf, 6 } });
    f[i]->SetCutBox({ { -2, 2, -1, 4, -3, 1 } });
    f[i]->Update();
    ++i;
  }
  EXPECT_TRUE(SameBits(f[0]->GetReferenceOutput(), f[1]->GetReferenceOutput()));
  EXPECT_TRUE(SameBits(f[0]->GetDependentOutput(), f[1]->GetDependentOutput()));
}

// Reference and dependent fill the domain, so the surface is sample 0 (weight step / 2): the
// dependent is composited over n = ceil(MM / step) samples, a path of n step - step / 2.
TEST(DependentRenderingSearchDepth, DependentIsCompositedOverTheSearchDepthBelowTheSurface)
{
  auto ref = Slab();
  auto dep = MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  const double b = 0.2, step = 0.5;
  auto rtf = Ramp(0.0, 0.05, 1.0, 0.05);
  auto dtf = Ramp(0.0, b, 1.0, b);
  for (double depth : { 0.0, 0.3, 3.0, 3.2, 7.7 })
  {
    auto f = MakeFilter(ref, dep, rtf, dtf, 3, 3, step);
    f->SetMode(Mode::Dependent);
    f->SetThreshold(1.0);
    f->SetSearchDepth(depth);
    f->Update();
    const double n = std::ceil(depth / step - 1e-9);
    const double expected = n > 0 ? 1 - std::pow(1 - b, n * step - step / 2) : 0.0;
    EXPECT_NEAR(Pixel(f->GetDependentOutput(), 1, 1)[3], expected, 1e-5) << depth;
  }
}

// A faint reference block |y| <= 6 (never opaque) with a dependent sphere inside it.
class InsideFixture : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Reference = MakeVolume({ 33, 33, 9 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
      return std::abs(p[1]) <= 6.0 ? 1.0f : 0.0f;
    });
    m_Dependent = MakeVolume({ 33, 33, 9 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
      return std::hypot(p[0] + 8, p[1], p[2]) <= 3.5 ? 1.0f : 0.0f;
    });
    m_RefTF = Ramp(0.0, 0.0, 1.0, 0.15);
    m_DepTF = Ramp(0.0, 0.0, 1.0, 0.5);
  }
  Filter::Pointer
  Render(double searchDepth)
  {
    auto f = MakeFilter(m_Reference, m_Dependent, m_RefTF, m_DepTF, 33, 9, 0.25);
    f->SetMode(Mode::Dependent);
    f->SetSearchDepth(searchDepth);
    f->Update();
    return f;
  }
  VolumeType::Pointer m_Reference, m_Dependent;
  PiecewiseLinearTransferFunction::Pointer m_RefTF, m_DepTF;
};

TEST_F(InsideFixture, SearchDepthZeroShowsNoDependent)
{
  auto f = Render(0.0);
  float most = 0.0f;
  for (unsigned i = 0; i < 33; ++i)
    for (unsigned j = 0; j < 9; ++j)
      most = std::max(most, Pixel(f->GetDependentOutput(), i, j)[3]);
  EXPECT_EQ(most, 0.0f);
  // ... while the plain dependent mode shows the sphere.
  float shown = 0.0f;
  auto g = Render(HUGE_VAL);
  for (unsigned i = 0; i < 33; ++i)
    shown = std::max(shown, Pixel(g->GetDependentOutput(), i, 4)[3]);
  EXPECT_GT(shown, 0.9f);
}

TEST_F(InsideFixture, LargeSearchDepthEqualsDependentMode)
{
  auto plain = Render(HUGE_VAL);
  auto large = Render(100.0);
  EXPECT_TRUE(SameBits(plain->GetDependentOutput(), large->GetDependentOutput()));
  // A search depth of 4 mm ends before the sphere's centre (surface at y = -7, sphere from -3.5).
  auto shallow = Render(4.0);
  EXPECT_LT(Pixel(shallow->GetDependentOutput(), 8, 4)[3], Pixel(plain->GetDependentOutput(), 8, 4)[3]);
}

// Intermix: the reference's opacities, the dependent's colour. The dependent's grey g = v / 40
// is constant along a ray (v = x + 20 varies across the picture), so the pixel is A * g.
TEST(DependentRenderingComparison, IntermixTakesOpacityFromTheReferenceAndColourFromTheDependent)
{
  auto ref = Slab();
  auto dep = MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType & p) {
    return static_cast<float>(p[0] + 20.0);
  });
  auto rtf = Ramp(0.0, 0.2, 1.0, 0.2);
  auto dtf = Ramp(0.0, 0.0, 40.0, 0.0, 0.0, 1.0); // transparent: colour only
  auto f = MakeFilter(ref, dep, rtf, dtf, 5, 5, 0.5);
  f->SetDependentCompositing(Compositing::Intermix);
  f->Update();
  auto over = MakeFilter(ref, dep, rtf, dtf, 5, 5, 0.5);
  over->Update();
  const CameraFrame & frame = f->GetCameraFrame();
  for (unsigned i = 0; i < 5; ++i)
  {
    const double x = frame.RayOrigin(i, 2)[0];
    if (std::abs(x) > 2.0)
      continue;
    const auto p = Pixel(f->GetDependentOutput(), i, 2);
    const auto r = Pixel(f->GetReferenceOutput(), i, 2);
    EXPECT_GT(p[3], 0.9f);
    EXPECT_EQ(p[3], r[3]); // the same opacities in the same order
    EXPECT_NEAR(p[0], r[3] * (x + 20.0) / 40.0, 1e-4);
    EXPECT_NEAR(p[1], p[0], 1e-6);
  }
  FloatImageType::IndexType c{ { 2, 2 } };
  EXPECT_EQ(f->GetTerminationDepthOutput()->GetPixel(c), over->GetTerminationDepthOutput()->GetPixel(c));
}

// MIP and average of v = y + 20 over the visible samples y_0 = -10, ..., y_t - step in front of
// the termination point y_t (the whole ray, to y = 10, in independent mode). Colour grey = v / 40.
TEST(DependentRenderingComparison, MaximumAndAverageAreOverTheVisiblePartOfTheRay)
{
  auto ref = Slab();
  auto dep = YRamp(41, 0.5);
  const double step = 0.25;
  auto rtf = Ramp(0.0, 0.3, 1.0, 0.3);
  auto dtf = Ramp(0.0, 0.0, 40.0, 0.0, 0.0, 1.0); // transparent everywhere: values still count
  for (Mode mode : { Mode::Dependent, Mode::Independent })
  {
    for (Compositing comp : { Compositing::Maximum, Compositing::Average })
    {
      auto f = MakeFilter(ref, dep, rtf, dtf, 3, 3, step);
      f->SetMode(mode);
      f->SetDependentCompositing(comp);
      f->Update();
      FloatImageType::IndexType c{ { 1, 1 } };
      const double yt = f->GetTerminationPointOutput()->GetPixel(c)[1];
      ASSERT_TRUE(std::isfinite(yt));
      const double yLast = mode == Mode::Dependent ? yt - step : 10.0;
      const double v = comp == Compositing::Maximum ? yLast + 20.0 : 0.5 * (-10.0 + yLast) + 20.0;
      const auto p = Pixel(f->GetDependentOutput(), 1, 1);
      EXPECT_EQ(p[3], 1.0f);
      EXPECT_NEAR(p[0], v / 40.0, 1e-4) << ToString(comp) << " " << ToString(mode);
    }
  }
}

// The slab's termination: sample 0 stands for step / 2, the others for a step.
TEST(DependentRenderingPick, PickReturnsTheAnalyticTerminationPointAndDependentValues)
{
  auto ref = Slab();
  auto dep = YRamp(41, 0.5);
  const double a = 0.3, threshold = 0.97, step = 0.25;
  auto rtf = Ramp(0.0, a, 1.0, a);
  auto dtf = Ramp(0.0, 0.0, 40.0, 0.1);
  auto f = MakeFilter(ref, dep, rtf, dtf, 3, 3, step);
  f->SetThreshold(threshold);
  const auto pick = f->Pick(1, 1);
  const long k = SamplesToOpacity(a, threshold, step / 2, step);
  const double yt = -10.0 + k * step;
  ASSERT_TRUE(pick.Hit);
  ASSERT_TRUE(pick.Terminated);
  EXPECT_NEAR(pick.TerminationPoint[1], yt, 1e-9);
  EXPECT_NEAR(pick.TerminationPoint[0], 0.0, 1e-9);
  EXPECT_NEAR(pick.TerminationPoint[2], 0.0, 1e-9);
  EXPECT_NEAR(pick.DepthMm, k * step, 1e-9);
  EXPECT_EQ(pick.SurfaceSample, 0);
  EXPECT_EQ(pick.DependentCount, k);
  EXPECT_NEAR(pick.DependentMaximum, yt - step + 20.0, 1e-4);
  EXPECT_NEAR(pick.DependentMean, 0.5 * (-10.0 + yt - step) + 20.0, 1e-4);
  // The picture's termination point is the same.
  f->Update();
  FloatImageType::IndexType c{ { 1, 1 } };
  EXPECT_NEAR(f->GetTerminationPointOutput()->GetPixel(c)[1], yt, 1e-5);
  EXPECT_THROW(f->Pick(3, 0), itk::ExceptionObject);
}

// An opaque wall |y| <= 1 seen from anterior (rays along +y): a cursor in front of it is drawn
// solid, one behind it dashed and dimmed, one in the wall solid only where its y line leaves
// the wall towards the camera.
TEST(DependentRenderingCursor, CursorLinesAreSolidInFrontOfTheWallAndDimmedBehindIt)
{
  auto ref = MakeVolume({ 33, 33, 9 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return std::abs(p[1]) <= 1.0 ? 1.0f : 0.0f;
  });
  auto tf = Ramp(0.0, 0.0, 1.0, 1.0);
  auto f = MakeFilter(ref, nullptr, tf, nullptr, 66, 18, 0.25);
  f->Update();
  const CameraFrame & frame = f->GetCameraFrame();
  CursorStyle style;
  style.HalfLengthMm = 3.5; // the z lines stay inside the domain (|z| <= 4)
  auto blank = [&]() {
    auto picture = RGBImageType::New();
    picture->SetRegions(f->GetReferenceOutput()->GetBufferedRegion());
    picture->Allocate();
    picture->FillBuffer(itk::RGBPixel<float>(0.0f));
    return picture;
  };
  auto at = [&](RGBImageType * picture, double x, double z) {
    const long column = std::lround((x - frame.Center[0]) / frame.PixelSpacing + 33 - 0.5);
    const long row = std::lround(9 - 0.5 - (z - frame.Center[2]) / frame.PixelSpacing);
    RGBImageType::IndexType idx{ { column, row } };
    return picture->GetPixel(idx);
  };
  {
    auto picture = blank();
    const auto n = DrawCursor(picture, frame, f->GetTerminationPointOutput(), { { -8, -8, 0 } }, style);
    EXPECT_GT(n.Visible, 0u);
    EXPECT_EQ(n.Hidden, 0u);
    EXPECT_EQ(at(picture, -8, 0)[0], 1.0f);
    EXPECT_EQ(at(picture, -8, 0)[2], 0.0f);
    EXPECT_EQ(at(picture, -4.5, 0)[1], 1.0f); // the x line's end
    EXPECT_EQ(at(picture, -3.5, 0)[1], 0.0f); // beyond it
  }
  {
    auto picture = blank();
    const auto n = DrawCursor(picture, frame, f->GetTerminationPointOutput(), { { 8, 8, 0 } }, style);
    EXPECT_EQ(n.Visible, 0u);
    EXPECT_GT(n.Hidden, 0u);
    EXPECT_FLOAT_EQ(at(picture, 8, 0)[0], 0.5f);
    // Dashed: 4 pixels on, 4 off from the centre (0.53 mm pixels), on both sides.
    EXPECT_FLOAT_EQ(at(picture, 9, 0)[0], 0.5f);
    EXPECT_FLOAT_EQ(at(picture, 10.5, 0)[0], 0.0f);
    EXPECT_FLOAT_EQ(at(picture, 7, 0)[0], 0.5f);
    EXPECT_FLOAT_EQ(at(picture, 5.5, 0)[0], 0.0f);
  }
  {
    auto picture = blank();
    const auto n = DrawCursor(picture, frame, f->GetTerminationPointOutput(), { { 8, 0, 0 } }, style);
    EXPECT_EQ(n.Visible, 1u); // the y line's pixel: its front part is before the wall
    EXPECT_EQ(at(picture, 8, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(at(picture, 9, 0)[0], 0.5f); // the x line runs inside the wall
  }
  // Lines longer than the picture cross it from edge to edge, whatever their length: 1e9 and
  // 1e30 mm draw what three picture diagonals do (1e9 took a minute, 1e15 did not end).
  {
    const double diagonal = frame.PixelSpacing * std::hypot(66.0, 18.0);
    std::vector<std::pair<std::size_t, std::size_t>> counts;
    for (double length : { 3.0 * diagonal, 1e9, 1e30 })
    {
      CursorStyle long_ = style;
      long_.HalfLengthMm = length;
      auto picture = blank();
      const auto n = DrawCursor(picture, frame, f->GetTerminationPointOutput(), { { -8, -8, 0 } }, long_);
      counts.emplace_back(n.Visible, n.Hidden);
      for (double x : { frame.Center[0] - 32.5 * frame.PixelSpacing, frame.Center[0] + 32.5 * frame.PixelSpacing })
      {
        EXPECT_GT(at(picture, x, 0)[0], 0.0f) << length << " at x " << x; // both ends of the row
      }
    }
    EXPECT_EQ(counts[1], counts[0]);
    EXPECT_EQ(counts[2], counts[0]);
  }
}

// Empty-space skipping leaps only over samples of opacity 0, with or without the new features.
TEST(DependentRenderingCutting, EmptySpaceSkippingChangesNoBitWithTheExplorationFeatures)
{
  auto ref = MakeVolume({ 40, 40, 40 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return std::hypot(p[0], p[1], p[2]) < 15 ? static_cast<float>(0.5 + 0.5 * std::sin(0.3 * p[0])) : 0.0f;
  });
  auto dep = MakeVolume({ 40, 40, 40 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return std::hypot(p[0] - 4, p[1], p[2] + 3) < 6 ? 1.0f : 0.0f;
  });
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.3);
  auto dtf = Ramp(0.2, 0.0, 1.0, 0.4);
  for (Compositing comp : { Compositing::Over, Compositing::Intermix, Compositing::Maximum, Compositing::Average })
  {
    for (int feature = 0; feature < 3; ++feature)
    {
      Filter::Pointer f[2];
      for (int skip = 0; skip < 2; ++skip)
      {
        f[skip] = MakeFilter(ref, dep, rtf, dtf, 32, 32, 0.4);
        f[skip]->GetCamera()->SetAzimuth(25);
        f[skip]->GetCamera()->SetElevation(-15);
        f[skip]->SetDependentCompositing(comp);
        f[skip]->SetEmptySpaceSkipping(skip == 1);
        if (feature == 0)
          f[skip]->SetCutBox({ { -20, 2, -20, 1, -5, 20 } });
        if (feature == 1)
          f[skip]->SetSearchDepth(6.0);
        if (feature == 2)
          f[skip]->SetClipBox({ { -kInf, 5, -kInf, kInf, -8, kInf } });
        f[skip]->Update();
      }
      EXPECT_TRUE(SameBits(f[0]->GetReferenceOutput(), f[1]->GetReferenceOutput())) << ToString(comp) << feature;
      EXPECT_TRUE(SameBits(f[0]->GetDependentOutput(), f[1]->GetDependentOutput())) << ToString(comp) << feature;
    }
  }
}
