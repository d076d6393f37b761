// The stress matrix of issue 5: hostile but legal scenes render without NaN or Inf (except the
// documented NaN of the termination maps where a ray does not terminate), without crash or
// hang, and agree with the double-precision reference renderer within stated tolerances.
//
// Tolerances (absolute, on premultiplied RGBA in [0,1]):
//   kColorTolerance 2e-3: the classification table (4096 to 4159 entries over the range)
//     and float accumulation; observed errors are below 1e-3.
//   kLongRayTolerance 5e-3: rays of 1e4..1e5 samples accumulate float rounding.
//   Termination depths: within one step (a ray whose opacity lands within float rounding of
//   the threshold may stop one sample earlier or later).
#include "depvrStressHelpers.h"
#include "depvrSigmoidTransferFunction.h"
#include "itkMultiThreaderBase.h"
#include <limits>

using namespace depvr;
using namespace depvr::stress;
using View = CameraEnums::View;

namespace
{
constexpr double kColorTolerance = 2e-3;
constexpr double kLongRayTolerance = 5e-3;
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

/** A ball of value 1 in a volume of 0, radius 0.35 of the smallest extent. */
VolumeType::Pointer
Ball(const std::array<unsigned, 3> & n, const std::array<double, 3> & spacing)
{
  double extent = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    if (n[a] > 1)
      extent = std::min(extent, (n[a] - 1) * spacing[a]);
  }
  const double r = 0.35 * extent;
  return MakeVolume(n, spacing, [&](const VolumeType::IndexType &, const VolumeType::PointType & p) {
    const double d = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return d < r ? 1.0f : static_cast<float>(std::max(0.0, 1.0 - (d - r) / (0.2 * extent)));
  });
}

void
ExpectAgrees(const VolumeType * ref, const VolumeType * dep, const TransferFunction * rtf,
             const TransferFunction * dtf, const RenderSetup & s, double tolerance, const std::string & what,
             unsigned stride = 1)
{
  auto f = Render(ref, dep, rtf, dtf, s);
  EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, what), 0);
  const Difference d = CompareWithReference(f, ref, dep, rtf, dtf, s, stride);
  EXPECT_LE(d.Color, tolerance) << what;
  EXPECT_LE(d.DepthSteps, 1.0 + 1e-6) << what;
  EXPECT_EQ(d.TerminationMismatch, 0) << what;
}

std::vector<RenderSetup>
AllViews(const RenderSetup & base)
{
  std::vector<RenderSetup> views;
  for (View v : { View::Right, View::Left, View::Anterior, View::Posterior, View::Superior, View::Inferior })
  {
    RenderSetup s = base;
    s.View = v;
    views.push_back(s);
  }
  // Face diagonal and body diagonal (35.26 deg = atan(1/sqrt 2)).
  RenderSetup s = base;
  s.Azimuth = 45.0;
  views.push_back(s);
  s.Elevation = std::atan(1.0 / std::sqrt(2.0)) * 180.0 / M_PI;
  views.push_back(s);
  return views;
}
} // namespace

TEST(Stress, NonFiniteVolumesAreEmpty)
{
  auto tf = Ramp(0.0, 0.5, 1.0, 1.0); // opaque even at its lowest value: NaN must not pick it
  auto mixed = MakeVolume({ 5, 6, 7 }, { 1, 1, 1 }, [](const VolumeType::IndexType & i, const VolumeType::PointType &) {
    const int k = (i[0] + i[1] + i[2]) % 3;
    return k == 0 ? kNaN : (k == 1 ? kInf : -kInf);
  });
  for (float value : { kNaN, kInf, -kInf })
  {
    auto v = Constant({ 5, 6, 7 }, { 1, 1, 1 }, value);
    for (const VolumeType * vol : { v.GetPointer(), mixed.GetPointer() })
    {
      for (bool shading : { false, true })
      {
        RenderSetup s;
        s.Shading = shading;
        s.Elevation = 20;
        s.Azimuth = 30;
        auto f = Render(vol, vol, tf, tf, s);
        const std::string what = "value " + std::to_string(value) + (shading ? " shaded" : "");
        EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, what), 0);
        const auto n = f->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels();
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i)
        {
          for (int k = 0; k < 4; ++k)
          {
            sum += f->GetReferenceOutput()->GetBufferPointer()[i][k] + f->GetDependentOutput()->GetBufferPointer()[i][k];
          }
        }
        EXPECT_EQ(sum, 0.0) << what << ": non-finite voxels must be empty";
      }
    }
  }
}

// Blocks of NaN, +Inf and -Inf voxels inside a ball: every sample whose trilinear stencil meets
// one is empty, as in the reference renderer given the same rule.
TEST(Stress, NonFiniteVoxelsInsideAFieldAgreeWithTheReference)
{
  auto ball = Ball({ 12, 12, 12 }, { 1, 1, 1 });
  auto holes = MakeVolume({ 12, 12, 12 }, { 1, 1, 1 }, [&](const VolumeType::IndexType & i, const VolumeType::PointType &) {
    const float v = ball->GetPixel(i);
    if (i[0] >= 3 && i[0] <= 4 && i[1] >= 2 && i[1] <= 8)
      return kNaN;
    if (i[0] >= 6 && i[0] <= 7 && i[2] >= 5 && i[2] <= 6)
      return kInf;
    if (i[0] == 9 && i[1] >= 4 && i[1] <= 5)
      return -kInf;
    return v;
  });
  auto tf = Ramp(0.0, 0.02, 1.0, 0.3);
  auto guarded = FiniteOnly(tf);
  for (RenderSetup s : AllViews(RenderSetup{}))
  {
    s.Width = s.Height = 13;
    s.Azimuth += 10; // off the voxel planes, where both interpolators see the same stencils
    s.Elevation += 7;
    auto f = Render(holes, holes, tf, tf, s);
    EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, "holes"), 0);
    const Difference d = CompareWithReference(f, holes, holes, guarded, guarded, s);
    EXPECT_LE(d.Color, kColorTolerance);
    EXPECT_EQ(d.TerminationMismatch, 0);
  }
  // Shaded: the gradient next to a non-finite voxel is missing; the output stays finite.
  RenderSetup s;
  s.Shading = true;
  s.Width = s.Height = 16;
  auto f = Render(holes, holes, tf, tf, s);
  EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, "holes shaded"), 0);
}

TEST(Stress, ConstantVolumesAgreeWithTheReferenceShadedAndNot)
{
  for (float value : { 0.0f, 0.5f, 1.0f })
  {
    auto v = Constant({ 6, 7, 8 }, { 1.0, 1.5, 0.7 }, value);
    auto tf = Ramp(0.0, 0.05, 1.0, 0.4);
    for (bool shading : { false, true })
    {
      for (RenderSetup s : AllViews(RenderSetup{}))
      {
        s.Shading = shading;
        ExpectAgrees(v, v, tf, tf, s, kColorTolerance, "constant " + std::to_string(value));
      }
    }
  }
}

TEST(Stress, OneVoxelAndOneLineVolumes)
{
  auto tf = Ramp(0.0, 0.0, 1.0, 0.8);
  const std::vector<std::array<unsigned, 3>> sizes{ { 1, 1, 1 }, { 1, 1, 9 }, { 9, 1, 1 }, { 1, 9, 1 }, { 1, 7, 5 } };
  for (const auto & n : sizes)
  {
    auto v = MakeVolume(n, { 1, 1, 1 }, [](const VolumeType::IndexType & i, const VolumeType::PointType &) {
      return 0.5f + 0.1f * static_cast<float>((i[0] + 2 * i[1] + 3 * i[2]) % 5);
    });
    for (RenderSetup s : AllViews(RenderSetup{}))
    {
      for (bool shading : { false, true })
      {
        s.Shading = shading;
        s.Width = 5;
        s.Height = 3;
        ExpectAgrees(v, v, tf, tf, s, kColorTolerance,
                     "size " + std::to_string(n[0]) + "x" + std::to_string(n[1]) + "x" + std::to_string(n[2]));
      }
    }
  }
}

TEST(Stress, ExtremeAndAnisotropicSpacing)
{
  const std::vector<std::array<double, 3>> spacings{
    { 0.001, 0.001, 0.001 }, { 1000, 1000, 1000 }, { 0.001, 1, 1000 }, { 1000, 0.001, 1 }, { 1, 1, 0.001 }
  };
  for (const auto & sp : spacings)
  {
    auto v = Ball({ 7, 8, 9 }, sp);
    auto tf = Ramp(0.0, 0.0, 1.0, 0.3);
    double extent = 0;
    for (int a = 0; a < 3; ++a)
      extent = std::max(extent, 8 * sp[a]);
    // A step resolving the smallest axis would take forever along the largest: steps relative to
    // the longest chord, and the default 0.5 mm (a single sample on tiny domains).
    for (double step : { 0.5, extent / 40 })
    {
      for (RenderSetup s : AllViews(RenderSetup{}))
      {
        s.Step = step;
        s.Width = s.Height = 6;
        s.Shading = true;
        ExpectAgrees(v, v, tf, tf, s, kColorTolerance,
                     "spacing " + std::to_string(sp[0]) + "," + std::to_string(sp[1]) + "," + std::to_string(sp[2]) +
                       " step " + std::to_string(step));
      }
    }
  }
}

TEST(Stress, StepsFromOneMicronToFiftyMillimetres)
{
  auto v = Ball({ 9, 9, 9 }, { 1.5, 1.5, 1.5 });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.5);
  for (double step : { 0.001, 0.01, 0.1, 1.0, 7.0, 50.0 })
  {
    for (RenderSetup s : AllViews(RenderSetup{}))
    {
      s.Step = step;
      s.Width = s.Height = step < 0.01 ? 3 : 7;
      s.Shading = true;
      ExpectAgrees(v, v, tf, tf, s, step < 0.01 ? kLongRayTolerance : kColorTolerance, "step " + std::to_string(step));
    }
  }
}

TEST(Stress, OpacityZeroAndOneEverywhere)
{
  auto v = Ball({ 8, 8, 8 }, { 1, 1, 1 });
  auto zero = Ramp(-1e6, 0.0, 1e6, 0.0);
  auto one = Ramp(-1e6, 1.0, 1e6, 1.0, 0.3, 0.9);
  for (RenderSetup s : AllViews(RenderSetup{}))
  {
    auto f = Render(v, v, zero, zero, s);
    EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, "opacity 0"), 0);
    const auto n = f->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
    {
      EXPECT_EQ(f->GetReferenceOutput()->GetBufferPointer()[i][3], 0.0f);
      EXPECT_TRUE(std::isnan(f->GetTerminationDepthOutput()->GetBufferPointer()[i]));
    }
    for (bool shading : { false, true })
    {
      s.Shading = shading;
      auto g = Render(v, v, one, one, s);
      EXPECT_EQ(CheckOutputsFinite(g, s.Threshold, "opacity 1"), 0);
      for (std::size_t i = 0; i < n; ++i)
      {
        const auto p = g->GetReferenceOutput()->GetBufferPointer()[i];
        EXPECT_TRUE(p[3] == 0.0f || p[3] == 1.0f) << p[3];
        if (p[3] == 1.0f)
        {
          EXPECT_EQ(g->GetTerminationDepthOutput()->GetBufferPointer()[i], 0.0f); // the entry sample
          EXPECT_EQ(g->GetDependentOutput()->GetBufferPointer()[i][3], 0.0f);   // nothing before it
        }
      }
      ExpectAgrees(v, v, one, one, s, kColorTolerance, "opacity 1");
    }
  }
}

TEST(Stress, ExtremeThresholds)
{
  auto v = Ball({ 10, 10, 10 }, { 1, 1, 1 });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.6);
  for (double threshold : { 0.01, 0.5, 0.9999, 1.0 })
  {
    for (RenderSetup s : AllViews(RenderSetup{}))
    {
      s.Threshold = threshold;
      s.Step = 0.25;
      s.Shading = true;
      ExpectAgrees(v, v, tf, tf, s, kColorTolerance, "threshold " + std::to_string(threshold));
    }
  }
}

// Values of magnitude up to 1e30 with a transfer function over that range, and gradients up to
// 1e33 per mm (spacing 0.001 mm) for the shading.
TEST(Stress, HugeValuesAndGradients)
{
  for (double spacing : { 1.0, 0.001 })
  {
    auto v = MakeVolume({ 9, 9, 9 }, { spacing, spacing, spacing },
                        [&](const VolumeType::IndexType & i, const VolumeType::PointType &) {
                          return static_cast<float>(1e30 * std::sin(0.7 * i[0] + 0.3 * i[1] - 0.5 * i[2]));
                        });
    auto tf = Ramp(-1e30, 0.0, 1e30, 0.9, 0.2, 1.0);
    auto clamped = Ramp(0.0, 0.0, 1.0, 0.9); // every positive value above its range
    for (const TransferFunction * f : { static_cast<TransferFunction *>(tf), static_cast<TransferFunction *>(clamped) })
    {
      for (RenderSetup s : AllViews(RenderSetup{}))
      {
        s.Shading = true;
        s.Step = 0.3 * spacing;
        s.Width = s.Height = 9;
        ExpectAgrees(v, v, f, f, s, kColorTolerance, "values 1e30, spacing " + std::to_string(spacing));
      }
    }
  }
}

// The same scene in units 1e-12 and 1e-30 times smaller (diffusivities in m^2/s, say) gives the
// same picture: the flat-gradient threshold is relative to the volume's range. An absolute one
// (gradients below 1e-10 per mm had no normal) left such volumes unlit.
TEST(Stress, TinyValuesShadeAsTheirUnitScaledVolume)
{
  const auto volume = [](double scale) {
    return MakeVolume({ 9, 9, 9 }, { 1, 1, 1 }, [scale](const VolumeType::IndexType & i, const VolumeType::PointType &) {
      return static_cast<float>(scale * (1.0 + std::sin(0.7 * i[0] + 0.3 * i[1] - 0.5 * i[2])));
    });
  };
  RenderSetup s;
  s.Shading = true;
  s.Step = 0.3;
  s.Width = s.Height = 9;
  s.Azimuth = 30.0;
  auto unit = volume(1.0);
  auto unitTf = Ramp(0.0, 0.0, 2.0, 0.9, 0.2, 1.0);
  auto g = Render(unit, unit, unitTf, unitTf, s);
  for (double scale : { 1e-12, 1e-30 })
  {
    auto v = volume(scale);
    auto tf = Ramp(0.0, 0.0, 2.0 * scale, 0.9, 0.2, 1.0);
    ExpectAgrees(v, v, tf, tf, s, kColorTolerance, "scale " + std::to_string(scale));
    auto f = Render(v, v, tf, tf, s);
    double largest = 0.0;
    for (unsigned j = 0; j < s.Height; ++j)
      for (unsigned i = 0; i < s.Width; ++i)
      {
        const itk::Index<2> idx{ { i, j } };
        for (int k = 0; k < 4; ++k)
          largest = std::max(largest, static_cast<double>(std::abs(f->GetReferenceOutput()->GetPixel(idx)[k] -
                                                                  g->GetReferenceOutput()->GetPixel(idx)[k])));
      }
    EXPECT_LE(largest, 1e-3) << "scale " << scale;
  }
}

TEST(Stress, OnePixelAndHugePictures)
{
  auto v = Ball({ 2, 3, 2 }, { 1, 1, 1 });
  auto tf = Ramp(0.0, 0.1, 1.0, 0.9);
  for (RenderSetup s : AllViews(RenderSetup{}))
  {
    s.Width = s.Height = 1;
    s.Shading = true;
    ExpectAgrees(v, v, tf, tf, s, kColorTolerance, "1x1");
  }
  RenderSetup s;
  s.Width = s.Height = 4096;
  s.Shading = true;
  s.Azimuth = 30;
  s.Elevation = 20;
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(2);
  auto f = Render(v, v, tf, tf, s);
  EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, "4096x4096"), 0);
  const Difference d = CompareWithReference(f, v, v, tf, tf, s, 257); // 16x16 of the pixels
  EXPECT_LE(d.Color, kColorTolerance);
  EXPECT_EQ(d.TerminationMismatch, 0);
}

// Rays exactly on the faces, edges and voxel planes: 11 voxels of 1 mm framed with a 5% margin
// in 11 pixels put the pixel centres on every voxel plane, the first and last on the faces; the
// diagonal views put them on the edges.
TEST(Stress, RaysGrazingFacesAndEdges)
{
  auto v = MakeVolume({ 11, 11, 11 }, { 1, 1, 1 }, [](const VolumeType::IndexType & i, const VolumeType::PointType &) {
    return 0.2f + 0.08f * static_cast<float>((i[0] * 7 + i[1] * 3 + i[2] * 5) % 10);
  });
  auto tf = Ramp(0.0, 0.0, 1.0, 0.5);
  for (RenderSetup s : AllViews(RenderSetup{}))
  {
    for (unsigned size : { 11u, 21u })
    {
      s.Width = s.Height = size;
      s.Shading = true;
      ExpectAgrees(v, v, tf, tf, s, kColorTolerance, "grazing " + std::to_string(size));
    }
  }
}

// 4000 mm rays of 40000 to 80000 samples, thin enough never to terminate.
TEST(Stress, LongRaysAccumulateWithoutDrift)
{
  auto v = MakeVolume({ 3, 3, 401 }, { 1, 1, 10 }, [](const VolumeType::IndexType & i, const VolumeType::PointType &) {
    return 0.5f + 0.5f * static_cast<float>(std::sin(0.05 * i[2]));
  });
  auto tf = Ramp(0.0, 0.0, 1.0, 4e-4);
  for (double step : { 0.1, 0.05 })
  {
    RenderSetup s;
    s.View = View::Superior;
    s.Width = s.Height = 2;
    s.Step = step;
    ExpectAgrees(v, v, tf, tf, s, kLongRayTolerance, "long rays step " + std::to_string(step));
  }
}

// The dependent's sigmoid with extreme slopes and offsets stays finite. It agrees with the
// reference only where the function's range (colour and sigmoid saturation, offset +- 8/slope)
// stays within a few orders of magnitude of the data: the classification table has 4096
// entries over that whole range (a known limit, docs/conventions.md).
TEST(Stress, ExtremeSigmoids)
{
  auto v = Ball({ 8, 8, 8 }, { 1, 1, 1 });
  auto rtf = Ramp(0.0, 0.0, 1.0, 0.2);
  for (double slope : { 1e-30, 1.0, 1e30, -1e30 })
  {
    for (double offset : { -1e30, 0.5, 1e30 })
    {
      auto dtf = SigmoidTransferFunction::New();
      dtf->SetOffset(offset);
      dtf->SetSlope(slope);
      dtf->SetMaximumOpacity(1.0);
      dtf->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
      RenderSetup s;
      auto f = Render(v, v, rtf, dtf, s);
      EXPECT_EQ(CheckOutputsFinite(f, s.Threshold, "sigmoid"), 0);
      double lower, upper;
      dtf->GetValueRange(lower, upper);
      if (upper - lower < 1e3)
      {
        const Difference d = CompareWithReference(f, v, v, rtf, dtf, s);
        EXPECT_LE(d.Color, kColorTolerance) << "slope " << slope << " offset " << offset;
      }
    }
  }
}
