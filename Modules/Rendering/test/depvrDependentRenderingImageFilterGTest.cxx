#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrPotsPhantom.h"
#include "depvrRayKernel.h"
#include "depvrReferenceRenderer.h"
#include "depvrTestVolumes.h"
#include "itkEuler3DTransform.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "gtest/gtest.h"
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

using namespace depvr;
using Filter = DependentRenderingImageFilter;
using Mode = DependentRenderingEnums::Mode;
using DepthLimit = DependentRenderingEnums::DepthLimit;
using namespace depvr::testing;

namespace
{
/** Optical depth of one ramp of width w mm rising from 0 to 1 with opacity a * v per mm,
 * integral of -ln(1 - a v(x)) dx, by composite Simpson with many panels (independent of the
 * renderer's quadrature). */
double
RampOpticalDepth(double a, double w)
{
  const int n = 20000;
  double s = 0;
  for (int i = 0; i <= n; ++i)
  {
    const double u = double(i) / n;
    const double f = -std::log(1 - a * u);
    s += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return s / (3.0 * n) * w;
}

} // namespace

// A slab seen head-on: voxel values 1 on z-indices [4, 16] and 0 elsewhere, z spacing 2 mm, so
// trilinear interpolation ramps it up over 2 mm at each face. With opacity a * v per mm the
// transmitted fraction is exp(-tau), tau = a' * plateau + 2 * ramp, a' = -ln(1 - a).
TEST(DependentRenderingImageFilter, SlabPixelIsOneMinusExpOfOpticalDepthAtEveryStep)
{
  const double dz = 2.0;
  auto ref = MakeVolume({ 9, 9, 21 }, { 1.0, 1.0, dz }, [&](const VolumeType::PointType & p) {
    const double k = p[2] / dz + 10.0; // z index
    return (k > 3.5 && k < 16.5) ? 1.0f : 0.0f;
  });
  for (double a : { 0.01, 0.05, 0.2 })
  {
    auto tf = Ramp(0.0, 0.0, 1.0, a);
    const double plateau = (16 - 4) * dz;
    const double tau = -std::log(1 - a) * plateau + 2 * RampOpticalDepth(a, dz);
    const double expected = 1 - std::exp(-tau);
    for (double step : { 0.1, 0.25, 0.5, 1.0, 2.0 })
    {
      auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Superior, 5, 5, step);
      f->SetThreshold(1.0);
      f->Update();
      const auto p = Pixel(f->GetReferenceOutput(), 2, 2);
      EXPECT_NEAR(p[3], expected, 0.5 / 255) << "a=" << a << " step=" << step;
      EXPECT_NEAR(p[0], expected, 0.5 / 255) << "a=" << a << " step=" << step;
    }
  }
}

// A slab filling the domain from the face the ray enters: opaque at depth
// ln(1 - threshold) / ln(1 - a) mm.
TEST(DependentRenderingImageFilter, TerminationPointIsWhereTheSlabBecomesOpaque)
{
  auto ref = MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  for (double a : { 0.3, 0.6 })
  {
    auto tf = Ramp(0.0, a, 1.0, a);
    for (double threshold : { 0.9, 0.97 })
    {
      const double depth = std::log(1 - threshold) / std::log(1 - a);
      for (double step : { 0.1, 0.25, 0.5, 1.0, 2.0 })
      {
        auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Anterior, 3, 3, step);
        f->SetThreshold(threshold);
        f->Update();
        FloatImageType::IndexType c{ { 1, 1 } };
        EXPECT_NEAR(f->GetTerminationDepthOutput()->GetPixel(c), depth, step) << a << " " << step;
        const auto point = f->GetTerminationPointOutput()->GetPixel(c);
        const double entryY = -10.0; // the anterior face, first voxel centre
        EXPECT_NEAR(point[1], entryY + depth, step);
        EXPECT_NEAR(point[0], 0.0, 1e-6);
        EXPECT_NEAR(point[2], 0.0, 1e-6);
        EXPECT_GE(f->GetReferenceOutput()->GetPixel(c)[3], threshold);
      }
    }
  }
}

// A wall of opacity 1 terminates at its first sample (depth 0), also when the opacity reaches 1
// exactly at the wall's value and the colours extend beyond it: the table read 0.9999 there,
// and the quarter-step end sample came out at 0.9, so the wall took a second sample.
TEST(DependentRenderingImageFilter, AnOpaqueWallTerminatesAtItsFirstSample)
{
  auto ref = MakeVolume({ 5, 41, 5 }, { 1, 0.5, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  auto tf = PiecewiseLinearTransferFunction::New();
  tf->SetOpacityPoints({ { 0.0, 0.0 }, { 1.0, 1.0 } });
  tf->SetColorPoints({ { 1.0, { { 0.3, 0.3, 0.3 } } }, { 2.0, { { 1, 1, 1 } } } });
  for (double step : { 0.25, 0.5, 1.0 })
  {
    auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Anterior, 3, 3, step);
    f->Update();
    FloatImageType::IndexType c{ { 1, 1 } };
    EXPECT_EQ(f->GetTerminationDepthOutput()->GetPixel(c), 0.0f) << step;
    EXPECT_EQ(f->GetReferenceOutput()->GetPixel(c)[3], 1.0f) << step;
  }
}

TEST(DependentRenderingImageFilter, RaysThatMissTheDomainAreEmptyWithoutTermination)
{
  auto ref = MakeVolume({ 8, 8, 8 }, { 1, 1, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  auto tf = Ramp(0.0, 1.0, 1.0, 1.0);
  auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Anterior, 64, 64, 0.5);
  f->GetCamera()->SetZoom(0.5); // the domain covers the middle half of the picture
  f->Update();
  FloatImageType::IndexType corner{ { 0, 0 } }, centre{ { 32, 32 } };
  EXPECT_TRUE(std::isnan(f->GetTerminationDepthOutput()->GetPixel(corner)));
  EXPECT_TRUE(std::isnan(f->GetTerminationPointOutput()->GetPixel(corner)[0]));
  EXPECT_EQ(Pixel(f->GetReferenceOutput(), 0, 0)[3], 0.0f);
  EXPECT_FALSE(std::isnan(f->GetTerminationDepthOutput()->GetPixel(centre)));
}

// An opaque wall at y = 0 (seen from anterior, -y); a dependent blob in front of it at x = -8
// and one behind it at x = +8.
class WallFixture : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    m_Reference = MakeVolume({ 33, 33, 9 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
      return std::abs(p[1]) <= 1.0 ? 1.0f : 0.0f;
    });
    m_Dependent = MakeVolume({ 33, 33, 9 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
      const bool front = std::hypot(p[0] + 8, p[1] + 8) <= 3 && std::abs(p[2]) <= 3;
      const bool back = std::hypot(p[0] - 8, p[1] - 8) <= 3 && std::abs(p[2]) <= 3;
      return front || back ? 1.0f : 0.0f;
    });
    m_RefTF = Ramp(0.0, 0.0, 1.0, 1.0);
    m_DepTF = Ramp(0.0, 0.0, 1.0, 0.5);
  }

  /** Dependent opacity at the picture columns of x = -8 (front) and x = +8 (behind). */
  std::pair<float, float>
  Render(Mode mode, DepthLimit limit)
  {
    auto f = MakeFilter(m_Reference, m_Dependent, m_RefTF, m_DepTF, CameraEnums::View::Anterior, 33, 9, 0.25);
    f->SetMode(mode);
    f->SetDepthLimit(limit);
    f->Update();
    // Anterior view: screen right is +x; column of world x from the frame.
    const CameraFrame & frame = f->GetCameraFrame();
    auto column = [&](double x) {
      return static_cast<unsigned>(std::lround((x - frame.Center[0]) / frame.PixelSpacing + 33 / 2.0 - 0.5));
    };
    return { Pixel(f->GetDependentOutput(), column(-8), 4)[3], Pixel(f->GetDependentOutput(), column(8), 4)[3] };
  }

  VolumeType::Pointer m_Reference, m_Dependent;
  PiecewiseLinearTransferFunction::Pointer m_RefTF, m_DepTF;
};

TEST_F(WallFixture, DependentBehindAnOpaqueWallContributesNothingInDependentMode)
{
  for (DepthLimit limit : { DepthLimit::SinglePass, DepthLimit::TwoPass })
  {
    const auto [front, behind] = Render(Mode::Dependent, limit);
    EXPECT_GT(front, 0.9f);
    EXPECT_EQ(behind, 0.0f);
  }
}

TEST_F(WallFixture, DependentBehindTheWallShowsInIndependentMode)
{
  const auto [front, behind] = Render(Mode::Independent, DepthLimit::TwoPass);
  EXPECT_GT(front, 0.9f);
  EXPECT_GT(behind, 0.9f);
  EXPECT_NEAR(front, Render(Mode::Dependent, DepthLimit::TwoPass).first, 1e-7);
}

TEST(DependentRenderingImageFilter, SinglePassAndTwoPassAgreeBitForBitOnThePhantom)
{
  auto phantom = PotsPhantom::New();
  phantom->SetSize(32);
  phantom->SetTolerance(1e-3);
  phantom->Generate();
  auto rtf = PiecewiseLinearTransferFunction::New();
  rtf->SetOpacityPoints({ { 0.3, 0.0 }, { 0.6, 0.4 }, { 1.0, 0.9 } });
  rtf->SetColorPoints({ { 0.5, { { 0.2, 0.8, 0.2 } } }, { 1.0, { { 0.8, 0.8, 0.8 } } } });
  auto dtf = Ramp(0.2, 0.0, 1.0, 0.3);
  for (CameraEnums::View view : { CameraEnums::View::Anterior, CameraEnums::View::Superior })
  {
    Filter::Pointer out[2];
    for (int i = 0; i < 2; ++i)
    {
      out[i] = MakeFilter(phantom->GetReference(), phantom->GetDependent(), rtf, dtf, view, 48, 40, 0.7);
      out[i]->GetCamera()->SetAzimuth(20);
      out[i]->GetCamera()->SetElevation(25);
      out[i]->SetShading(true);
      out[i]->SetMode(Mode::Fused);
      out[i]->SetDepthLimit(i == 0 ? DepthLimit::SinglePass : DepthLimit::TwoPass);
      out[i]->Update();
    }
    EXPECT_TRUE(SameBits(out[0]->GetReferenceOutput(), out[1]->GetReferenceOutput()));
    EXPECT_TRUE(SameBits(out[0]->GetDependentOutput(), out[1]->GetDependentOutput()));
    EXPECT_TRUE(SameBits(out[0]->GetTerminationDepthOutput(), out[1]->GetTerminationDepthOutput()));
    EXPECT_GT(out[0]->GetDependentSampleCount(), 0u);
  }
}

TEST(DependentRenderingImageFilter, SinglePassAndTwoPassAgreeBitForBitOnRandomVolumes)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 4; ++trial)
  {
    auto ref = MakeVolume({ 13, 17, 11 }, { 1.0, 0.8, 1.3 }, [&](const VolumeType::PointType &) { return u(rng); });
    auto dep = MakeVolume({ 9, 7, 10 }, { 1.7, 2.1, 1.4 }, [&](const VolumeType::PointType &) { return u(rng); });
    auto rtf = Ramp(0.2, 0.0, 1.0, 0.5 + 0.1 * trial);
    auto dtf = Ramp(0.0, 0.0, 1.0, 0.2);
    Filter::Pointer out[2];
    for (int i = 0; i < 2; ++i)
    {
      out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Right, 31, 29, 0.3 + 0.2 * trial);
      out[i]->GetCamera()->SetAzimuth(13 * trial);
      out[i]->GetCamera()->SetElevation(-17 * trial);
      out[i]->SetShading(trial % 2 == 0);
      out[i]->SetMode(Mode::Dependent);
      out[i]->SetDepthLimit(i == 0 ? DepthLimit::SinglePass : DepthLimit::TwoPass);
      out[i]->Update();
    }
    EXPECT_TRUE(SameBits(out[0]->GetDependentOutput(), out[1]->GetDependentOutput())) << trial;
    EXPECT_TRUE(SameBits(out[0]->GetTerminationDepthOutput(), out[1]->GetTerminationDepthOutput())) << trial;
  }
}

// The renderer against the plain double-precision implementation of the same model.
TEST(DependentRenderingImageFilter, AgreesWithTheIndependentReferenceRenderer)
{
  auto smooth = [](double ox, double oy, double oz, double s) {
    return [=](const VolumeType::PointType & p) {
      const double r2 = (p[0] - ox) * (p[0] - ox) + (p[1] - oy) * (p[1] - oy) + (p[2] - oz) * (p[2] - oz);
      return static_cast<float>(std::exp(-r2 / (2 * s * s)) + 0.3 * std::sin(0.3 * p[0]) * std::cos(0.2 * p[2]));
    };
  };
  VolumeType::DirectionType oblique;
  const double c = std::cos(0.3), s = std::sin(0.3);
  oblique(0, 0) = c, oblique(0, 1) = -s, oblique(0, 2) = 0;
  oblique(1, 0) = s, oblique(1, 1) = c, oblique(1, 2) = 0;
  oblique(2, 0) = 0, oblique(2, 1) = 0, oblique(2, 2) = 1;
  auto ref = MakeVolume({ 24, 20, 22 }, { 1.0, 1.2, 0.9 }, smooth(2, -1, 0, 5), &oblique);
  auto dep = MakeVolume({ 15, 16, 14 }, { 1.5, 1.3, 1.6 }, smooth(-3, 2, 1, 4));
  auto rtf = PiecewiseLinearTransferFunction::New();
  rtf->SetOpacityPoints({ { 0.1, 0.0 }, { 0.6, 0.35 }, { 1.0, 0.8 } });
  rtf->SetColorPoints({ { 0.0, { { 0.9, 0.4, 0.1 } } }, { 1.0, { { 0.2, 0.6, 1.0 } } } });
  auto dtf = Ramp(0.0, 0.0, 1.2, 0.25);
  for (bool shading : { false, true })
  {
    auto f = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 40, 36, 0.4);
    f->GetCamera()->SetAzimuth(35);
    f->GetCamera()->SetElevation(20);
    f->SetShading(shading);
    f->SetMode(Mode::Fused);
    f->Update();
    depvr::testing::ReferenceSettings settings;
    settings.Step = 0.4;
    settings.Shading = shading;
    depvr::testing::ReferenceRenderer truth(ref, dep, rtf, dtf, f->GetCameraFrame(), settings);
    double worst = 0;
    int depthMismatches = 0;
    for (unsigned j = 0; j < 36; ++j)
      for (unsigned i = 0; i < 40; ++i)
      {
        const auto t = truth.Render(i, j);
        const auto r = Pixel(f->GetReferenceOutput(), i, j);
        const auto d = Pixel(f->GetDependentOutput(), i, j);
        for (int k = 0; k < 4; ++k)
        {
          worst = std::max(worst, std::abs(r[k] - t.Reference[k]));
          worst = std::max(worst, std::abs(d[k] - t.Dependent[k]));
        }
        FloatImageType::IndexType idx{ { i, j } };
        const float depth = f->GetTerminationDepthOutput()->GetPixel(idx);
        if (std::isnan(depth) != std::isnan(t.Depth) || (!std::isnan(depth) && std::abs(depth - t.Depth) > 1e-4))
          ++depthMismatches;
      }
    EXPECT_LT(worst, 2e-3) << "shading " << shading;
    // A ray whose opacity lands within float rounding of the threshold may stop one sample apart.
    EXPECT_LE(depthMismatches, 2) << "shading " << shading;
  }
}

// DESIGN.md 2: a marker at the subject's left (+x), anterior (-y) or superior (+z) side appears
// where the named view puts it. Expectations written from the text, not from the camera code.
TEST(DependentRenderingImageFilter, MarkersAppearOnTheSideTheNamedViewPrescribes)
{
  struct Case
  {
    CameraEnums::View view;
    std::array<double, 3> marker;
    int expectedColumnSide; // -1 left half, +1 right half, 0 centre
    int expectedRowSide;    // -1 top half, +1 bottom half, 0 centre
  };
  const std::vector<Case> cases = {
    { CameraEnums::View::Anterior, { { 10, 0, 0 } }, +1, 0 },  // facing the subject: its left on our right
    { CameraEnums::View::Posterior, { { 10, 0, 0 } }, -1, 0 },
    { CameraEnums::View::Superior, { { 10, 0, 0 } }, -1, 0 },  // from above, anterior up: left on the left
    { CameraEnums::View::Inferior, { { 10, 0, 0 } }, +1, 0 },
    { CameraEnums::View::Right, { { 0, -10, 0 } }, +1, 0 },    // right view: anterior on the right
    { CameraEnums::View::Left, { { 0, -10, 0 } }, -1, 0 },
    { CameraEnums::View::Anterior, { { 0, 0, 10 } }, 0, -1 },  // superior at the top of side views
    { CameraEnums::View::Right, { { 0, 0, 10 } }, 0, -1 },
    { CameraEnums::View::Superior, { { 0, -10, 0 } }, 0, -1 }, // anterior at the top seen from above
    { CameraEnums::View::Inferior, { { 0, -10, 0 } }, 0, -1 },
  };
  auto tf = Ramp(0.0, 0.0, 1.0, 1.0);
  for (const Case & c : cases)
  {
    auto ref = MakeVolume({ 31, 31, 31 }, { 1, 1, 1 }, [&](const VolumeType::PointType & p) {
      const double d = std::hypot(p[0] - c.marker[0], p[1] - c.marker[1], p[2] - c.marker[2]);
      return d <= 3.0 ? 1.0f : 0.0f;
    });
    auto f = MakeFilter(ref, nullptr, tf, nullptr, c.view, 64, 64, 0.5);
    f->Update();
    double sx = 0, sy = 0, sw = 0;
    for (unsigned j = 0; j < 64; ++j)
      for (unsigned i = 0; i < 64; ++i)
      {
        const double a = Pixel(f->GetReferenceOutput(), i, j)[3];
        sx += a * (i + 0.5);
        sy += a * (j + 0.5);
        sw += a;
      }
    ASSERT_GT(sw, 0) << c.view;
    const double cx = sx / sw - 32, cy = sy / sw - 32;
    auto side = [](double x) { return x > 4 ? 1 : (x < -4 ? -1 : 0); };
    EXPECT_EQ(side(cx), c.expectedColumnSide) << c.view << " marker " << c.marker[0] << "," << c.marker[1] << ","
                                              << c.marker[2];
    EXPECT_EQ(side(cy), c.expectedRowSide) << c.view;
  }
}

// The same smooth dependent field stored on the reference grid, and on grids of its own with a
// permuted and flipped direction matrix: the renderer samples all at the same world points. On a
// permuted grid with the same voxel centres the pictures agree to rounding; at half resolution
// within trilinear interpolation error.
TEST(DependentRenderingImageFilter, DependentOnItsOwnGridMatchesItOnTheReferenceGrid)
{
  auto field = [](const VolumeType::PointType & p) {
    return static_cast<float>(std::exp(-((p[0] - 3) * (p[0] - 3) + (p[1] + 2) * (p[1] + 2) + p[2] * p[2]) / 128.0));
  };
  auto ref = MakeVolume({ 41, 41, 41 }, { 1, 1, 1 }, [](const VolumeType::PointType &) { return 0.0f; });
  auto onReferenceGrid = MakeVolume({ 41, 41, 41 }, { 1, 1, 1 }, field);
  VolumeType::DirectionType permuted;
  permuted.Fill(0);
  permuted(0, 1) = 1;  // index axis 1 runs along +x
  permuted(1, 2) = -1; // index axis 2 along -y
  permuted(2, 0) = 1;  // index axis 0 along +z
  VolumeType::PointType origin;
  origin[0] = -20, origin[1] = 20, origin[2] = -20; // voxel 0 at (x, y, z) = (-20, +20, -20)
  auto sameLattice = MakeVolume({ 41, 41, 41 }, { 1, 1, 1 }, field, &permuted, &origin);
  auto halfResolution = MakeVolume({ 21, 21, 21 }, { 2, 2, 2 }, field, &permuted, &origin);
  auto rtf = Ramp(0.0, 0.0, 1.0, 0.0);
  auto dtf = Ramp(0.0, 0.0, 1.0, 0.3);
  for (CameraEnums::View view : { CameraEnums::View::Anterior, CameraEnums::View::Left })
  {
    auto a = MakeFilter(ref, onReferenceGrid, rtf, dtf, view, 48, 48, 0.5);
    auto b = MakeFilter(ref, sameLattice, rtf, dtf, view, 48, 48, 0.5);
    auto c = MakeFilter(ref, halfResolution, rtf, dtf, view, 48, 48, 0.5);
    for (auto & f : { a, b, c })
    {
      f->SetMode(Mode::Independent);
      f->GetCamera()->SetAzimuth(10);
      f->Update();
    }
    double same = 0, half = 0, peak = 0;
    for (unsigned j = 0; j < 48; ++j)
      for (unsigned i = 0; i < 48; ++i)
      {
        const float pa = Pixel(a->GetDependentOutput(), i, j)[3];
        same = std::max(same, double(std::abs(pa - Pixel(b->GetDependentOutput(), i, j)[3])));
        half = std::max(half, double(std::abs(pa - Pixel(c->GetDependentOutput(), i, j)[3])));
        peak = std::max(peak, double(pa));
      }
    EXPECT_GT(peak, 0.5);
    EXPECT_LT(same, 1e-5) << view;
    EXPECT_LT(half, 0.01) << view; // trilinear error of an 8 mm Gaussian at 2 mm spacing
  }
}

// Transform maps reference points to dependent points: a dependent blob at (+5, 0, 0) in its
// own space, with the transform p -> p + (5, 0, 0), shows at reference x = 0.
TEST(DependentRenderingImageFilter, TransformMapsReferencePointsToDependentPoints)
{
  auto blob = [](double cx) {
    return [cx](const VolumeType::PointType & p) {
      return static_cast<float>(std::exp(-((p[0] - cx) * (p[0] - cx) + p[1] * p[1] + p[2] * p[2]) / 20.0));
    };
  };
  auto ref = MakeVolume({ 31, 31, 31 }, { 1, 1, 1 }, [](const VolumeType::PointType &) { return 0.0f; });
  auto shifted = MakeVolume({ 41, 31, 31 }, { 1, 1, 1 }, blob(5.0));
  auto centred = MakeVolume({ 31, 31, 31 }, { 1, 1, 1 }, blob(0.0));
  auto transform = itk::Euler3DTransform<double>::New();
  itk::Euler3DTransform<double>::OutputVectorType t;
  t[0] = 5, t[1] = 0, t[2] = 0;
  transform->SetTranslation(t);
  auto rtf = Ramp(0.0, 0.0, 1.0, 0.0);
  auto dtf = Ramp(0.0, 0.0, 1.0, 0.3);
  auto a = MakeFilter(ref, shifted, rtf, dtf, CameraEnums::View::Anterior, 40, 40, 0.5);
  a->SetTransform(transform);
  auto b = MakeFilter(ref, centred, rtf, dtf, CameraEnums::View::Anterior, 40, 40, 0.5);
  for (auto & f : { a, b })
  {
    f->SetMode(Mode::Independent);
    f->Update();
  }
  double worst = 0;
  for (unsigned j = 0; j < 40; ++j)
    for (unsigned i = 0; i < 40; ++i)
      worst = std::max(worst, double(std::abs(Pixel(a->GetDependentOutput(), i, j)[3] -
                                              Pixel(b->GetDependentOutput(), i, j)[3])));
  EXPECT_LT(worst, 1e-5);
}

TEST(DependentRenderingImageFilter, ResultDoesNotDependOnTheNumberOfThreads)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto ref = MakeVolume({ 20, 20, 20 }, { 1, 1, 1 }, [&](const VolumeType::PointType &) { return u(rng); });
  auto dep = MakeVolume({ 20, 20, 20 }, { 1, 1, 1 }, [&](const VolumeType::PointType &) { return u(rng); });
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.4);
  auto dtf = Ramp(0.0, 0.0, 1.0, 0.2);
  Filter::Pointer out[2];
  for (int i = 0; i < 2; ++i)
  {
    out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 50, 50, 0.5);
    out[i]->SetShading(true);
    out[i]->SetMode(Mode::Fused);
    out[i]->GetMultiThreader()->SetMaximumNumberOfThreads(i == 0 ? 1 : 2);
    out[i]->SetNumberOfWorkUnits(i == 0 ? 1 : 7);
    out[i]->Update();
    // The passes split the picture as the filter says, not into the threader's default pieces.
    EXPECT_EQ(out[i]->GetMultiThreader()->GetNumberOfWorkUnits(), i == 0 ? 1u : 7u);
  }
  EXPECT_TRUE(SameBits(out[0]->GetReferenceOutput(), out[1]->GetReferenceOutput()));
  EXPECT_TRUE(SameBits(out[0]->GetDependentOutput(), out[1]->GetDependentOutput()));
}

TEST(DependentRenderingImageFilter, NaNVoxelsAndConstantVolumesRenderFinite)
{
  auto ref = MakeVolume({ 10, 10, 10 }, { 1, 1, 1 }, [](const VolumeType::PointType & p) {
    return p[0] > 0 ? std::nanf("") : 0.5f;
  });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.5);
  auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Anterior, 16, 16, 0.5);
  f->SetShading(true);
  f->Update();
  bool finite = true;
  for (unsigned j = 0; j < 16; ++j)
    for (unsigned i = 0; i < 16; ++i)
      for (int k = 0; k < 4; ++k)
        finite = finite && std::isfinite(Pixel(f->GetReferenceOutput(), i, j)[k]);
  EXPECT_TRUE(finite);
  // Constant half (x < 0, zero gradient): ambient + diffuse colour, no NaN.
  EXPECT_GT(Pixel(f->GetReferenceOutput(), 3, 8)[3], 0.5f);
}

TEST(DependentRenderingImageFilter, ModesNeedWhatTheyUse)
{
  auto ref = MakeVolume({ 4, 4, 4 }, { 1, 1, 1 }, [](const VolumeType::PointType &) { return 1.0f; });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.5);
  auto f = MakeFilter(ref, nullptr, tf, nullptr, CameraEnums::View::Anterior, 4, 4, 0.5);
  f->SetMode(Mode::Dependent);
  EXPECT_THROW(f->Update(), itk::ExceptionObject);
  f->SetMode(Mode::Reference);
  f->SetStep(0.0);
  EXPECT_THROW(f->Update(), itk::ExceptionObject);
  f->SetStep(0.5);
  f->SetThreshold(1.5);
  EXPECT_THROW(f->Update(), itk::ExceptionObject);
}
