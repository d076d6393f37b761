// The background estimate behind the default transfer functions, and the sigmoid's cutoff.
#include "depvrBackgroundEstimate.h"
#include "depvrSigmoidTransferFunction.h"
#include "depvrVolumeStatistics.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"
#include <cmath>
#include <random>

using namespace depvr;

namespace
{
/** A 48^3 volume: Gaussian noise (mean level, standard deviation noise) everywhere, plus a
 * central cube of a quarter of the voxels (edge 30) at `object` (with the same noise). */
VolumeType::Pointer
NoisyObject(double level, double noise, double object, unsigned seed = 7)
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { 48, 48, 48 } });
  v->SetRegions(region);
  v->Allocate();
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  for (itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && i[a] >= 9 && i[a] < 39;
    it.Set(static_cast<float>((inside ? object : level) + n(rng)));
  }
  return v;
}
} // namespace

TEST(BackgroundEstimate, GaussianBackgroundIsFoundWithItsLevelAndNoise)
{
  const auto v = NoisyObject(0.2, 0.5, 10.0);
  const BackgroundEstimate b = EstimateBackground(v);
  EXPECT_TRUE(b.Noisy);
  EXPECT_NEAR(b.Level, 0.2, 0.1);
  EXPECT_NEAR(b.Noise, 0.5, 0.05); // 10%
  EXPECT_DOUBLE_EQ(b.Threshold, b.Level + kBackgroundNoiseMultiple * b.Noise);
  EXPECT_GT(b.Fraction, 0.5);
  // The foreground's percentiles are the object's: its median is 10 (noise 0.5).
  EXPECT_NEAR(ForegroundPercentiles(v, b, { 50.0 })[0], 10.0, 0.1);
}

// An object in 0.02% of the voxels leaves P1..P99 all background: the level sits in its middle,
// and the "bottom quarter of P1..P99" rule alone called the volume not noisy (defaults then showed
// the whole field of view's noise). Pure noise, with no object, stays not noisy.
TEST(BackgroundEstimate, SmallObjectInAWideNoisyFieldOfViewIsFound)
{
  auto make = [](bool withObject) {
    auto v = VolumeType::New();
    VolumeType::RegionType region;
    region.SetSize({ { 64, 64, 64 } });
    v->SetRegions(region);
    v->Allocate();
    std::mt19937 rng(11);
    std::normal_distribution<double> n(100.0, 10.0);
    for (itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region); !it.IsAtEnd(); ++it)
    {
      const auto i = it.GetIndex();
      const bool inside = withObject && i[0] >= 30 && i[0] < 34 && i[1] >= 30 && i[1] < 34 && i[2] >= 30 && i[2] < 34;
      it.Set(static_cast<float>(inside ? 1000.0 + n(rng) : n(rng)));
    }
    return v;
  };
  const BackgroundEstimate b = EstimateBackground(make(true));
  EXPECT_TRUE(b.Noisy);
  EXPECT_NEAR(b.Level, 100.0, 2.0);
  EXPECT_NEAR(b.Noise, 10.0, 1.0);
  EXPECT_GT(b.Fraction, 0.99);
  EXPECT_FALSE(EstimateBackground(make(false)).Noisy);
}

TEST(BackgroundEstimate, NegativeBackgroundOfAirIsFound)
{
  // CT-like: air at -1000 HU with noise 10 around tissue at 40.
  const BackgroundEstimate b = EstimateBackground(NoisyObject(-1000.0, 10.0, 40.0));
  EXPECT_TRUE(b.Noisy);
  EXPECT_NEAR(b.Level, -1000.0, 3.0);
  EXPECT_NEAR(b.Noise, 10.0, 1.0);
}

TEST(BackgroundEstimate, ExactZeroBackgroundIsNotNoisyAndKeepsTheNonZeroPercentiles)
{
  const auto v = NoisyObject(0.0, 0.0, 5.0);
  const BackgroundEstimate b = EstimateBackground(v);
  EXPECT_FALSE(b.Noisy);
  EXPECT_EQ(b.Level, 0.0);
  EXPECT_EQ(b.Noise, 0.0);
  const std::vector<double> q{ 1.0, 50.0, 99.0 };
  EXPECT_EQ(ForegroundPercentiles(v, b, q), NonZeroPercentiles(v, q));
}

TEST(SigmoidTransferFunction, CutoffIsZeroAtAndBelowItContinuousAndReachesTheMaximum)
{
  auto f = SigmoidTransferFunction::New();
  f->SetOffset(5.0);
  f->SetSlope(1.0);
  f->SetMaximumOpacity(0.3);
  const double thesis = f->EvaluateOpacity(3.0); // no cutoff: the thesis' formula
  EXPECT_EQ(thesis, 0.3 * 0.5 * (1.0 + std::tanh(3.0 - 5.0)));
  EXPECT_TRUE(f->GetBreakpoints().empty());
  f->SetLowerCutoff(2.0);
  EXPECT_EQ(f->EvaluateOpacity(2.0), 0.0);
  EXPECT_EQ(f->EvaluateOpacity(-100.0), 0.0);
  EXPECT_LT(f->EvaluateOpacity(2.0 + 1e-9), 1e-9);
  EXPECT_NEAR(f->EvaluateOpacity(60.0), 0.3, 1e-12);
  const double c = 0.3 * 0.5 * (1.0 + std::tanh(2.0 - 5.0));
  EXPECT_NEAR(f->EvaluateOpacity(3.0), 0.3 * (thesis - c) / (0.3 - c), 1e-15);
  double lower, upper;
  f->GetValueRange(lower, upper);
  EXPECT_LE(lower, 2.0);
  EXPECT_EQ(f->GetBreakpoints(), std::vector<double>{ 2.0 });
}
