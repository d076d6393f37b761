// The statistics behind the default transfer functions, on volumes whose percentiles are known.
#include "depvrVolumeStatistics.h"
#include "gtest/gtest.h"
#include <functional>

using namespace depvr;

namespace
{
VolumeType::Pointer
Volume(unsigned n, const std::function<float(unsigned, unsigned, unsigned)> & f)
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { n, n, n } });
  v->SetRegions(region);
  v->Allocate();
  float * d = v->GetBufferPointer();
  for (unsigned z = 0; z < n; ++z)
    for (unsigned y = 0; y < n; ++y)
      for (unsigned x = 0; x < n; ++x)
        *d++ = f(x, y, z);
  return v;
}
} // namespace

// A mask: every non-zero voxel is 1, so P10 = P50 = 1. The ramp must end at 1 (1 gets the
// opacity and the white of the default) and start at the background 0; it used to start at 1
// and make the mask transparent.
TEST(DefaultRampRange, OfAMaskRunsFromItsBackgroundToItsValue)
{
  const auto mask = Volume(21, [](unsigned x, unsigned y, unsigned z) {
    return (x - 10.0) * (x - 10.0) + (y - 10.0) * (y - 10.0) + (z - 10.0) * (z - 10.0) < 9.0 ? 1.0f : 0.0f;
  });
  const auto p = NonZeroPercentiles(mask, { 10.0, 50.0 });
  ASSERT_EQ(p[0], 1.0);
  ASSERT_EQ(p[1], 1.0);
  const auto r = DefaultRampRange(mask, p[0], p[1], 1e-6);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 1.0);
  // A stray negative voxel does not move the start below the zero background (it made the
  // background a grey fog at 0.3 per mm).
  mask->GetBufferPointer()[0] = -1.0f;
  const auto q = DefaultRampRange(mask, p[0], p[1], 1e-6);
  EXPECT_EQ(q[0], 0.0);
  EXPECT_EQ(q[1], 1.0);
}

// The flat-gradient threshold follows the bulk of the values (P1..P99 of the non-zero voxels),
// not an outlier: one voxel of 1e12 among values 10 and 20 leaves it at 1e-6 * 10 per mm. With
// the full range it was 1e6 per mm, and every gradient of the volume counted as flat.
TEST(FlatGradientThreshold, FollowsTheBulkOfTheValuesAndTheFinestSpacing)
{
  auto v = Volume(20, [](unsigned x, unsigned, unsigned) { return x < 10 ? 10.0f : 20.0f; });
  v->GetBufferPointer()[777] = 1e12f;
  EXPECT_NEAR(FlatGradientThreshold(v), 1e-5, 1e-12);
  const double spacing[3] = { 2.0, 0.5, 1.0 };
  v->SetSpacing(spacing);
  EXPECT_NEAR(FlatGradientThreshold(v), 2e-5, 1e-12); // per mm: the finest spacing, 0.5 mm
  const auto constant = Volume(4, [](unsigned, unsigned, unsigned) { return 3.0f; });
  EXPECT_EQ(FlatGradientThreshold(constant), 0.0);
}

TEST(DefaultRampRange, OfAConstantVolumeEndsAtItsValueAndOfZerosStaysAtZero)
{
  const auto constant = Volume(4, [](unsigned, unsigned, unsigned) { return 5.0f; });
  const auto r = DefaultRampRange(constant, 5.0, 5.0, 0.25);
  EXPECT_EQ(r[0], 4.75);
  EXPECT_EQ(r[1], 5.0);
  const auto zeros = Volume(4, [](unsigned, unsigned, unsigned) { return 0.0f; });
  const auto z = DefaultRampRange(zeros, 0.0, 0.0, 0.25);
  EXPECT_EQ(z[0], 0.0);
  EXPECT_EQ(z[1], 0.25);
  // Distinct percentiles pass through unchanged.
  const auto d = DefaultRampRange(constant, 1.0, 3.0, 0.25);
  EXPECT_EQ(d[0], 1.0);
  EXPECT_EQ(d[1], 3.0);
}

// A few non-zero voxels in a volume of more than 2^18 voxels fall between the subsample's
// voxels: the percentiles must still be theirs, not the zeros'.
TEST(NonZeroPercentiles, FindASmallObjectBetweenTheSubsamplesVoxels)
{
  const auto v = Volume(100, [](unsigned x, unsigned y, unsigned z) { // subsample stride 3
    return x == 41 && y == 40 && z >= 40 && z < 42 ? 7.0f : 0.0f; // voxels 404041, 414041: not multiples of 3
  });
  const auto p = NonZeroPercentiles(v, { 1.0, 99.0 });
  EXPECT_EQ(p[0], 7.0);
  EXPECT_EQ(p[1], 7.0);
}
