// Window/level (both thesis modes) and gradient weighting against hand-computed values.
#include "depvrGradientWeightingImageFilter.h"
#include "depvrWindowLevelImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"
#include <cmath>

using namespace depvr;

namespace
{
/** 5x3x3 voxels of 1 mm, value 2 * i along x: a ramp whose central-difference gradient is 2 mm^-1
 * inside and 1 mm^-1 on the two x faces (ITK's zero-flux boundary repeats the edge voxel). */
VolumeType::Pointer
Ramp()
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { 5, 3, 3 } });
  v->SetRegions(region);
  v->Allocate();
  itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region);
  for (; !it.IsAtEnd(); ++it)
    it.Set(2.0f * static_cast<float>(it.GetIndex()[0]));
  return v;
}
} // namespace

TEST(WindowLevel, ClampModeFollowsFigure512)
{
  using F = WindowLevelImageFilter<VolumeType>;
  const auto mode = WindowLevelEnums::Mode::Clamp;
  EXPECT_DOUBLE_EQ(F::Map(1.0, 2.0, 6.0, mode), 0.0);
  EXPECT_DOUBLE_EQ(F::Map(2.0, 2.0, 6.0, mode), 0.0);
  EXPECT_DOUBLE_EQ(F::Map(3.0, 2.0, 6.0, mode), 0.25);
  EXPECT_DOUBLE_EQ(F::Map(6.0, 2.0, 6.0, mode), 1.0);
  EXPECT_DOUBLE_EQ(F::Map(9.0, 2.0, 6.0, mode), 1.0);
}

TEST(WindowLevel, ZeroModeFollowsFigure513)
{
  using F = WindowLevelImageFilter<VolumeType>;
  const auto mode = WindowLevelEnums::Mode::ZeroOutside;
  EXPECT_DOUBLE_EQ(F::Map(1.0, 2.0, 6.0, mode), 0.0);
  EXPECT_DOUBLE_EQ(F::Map(5.0, 2.0, 6.0, mode), 0.75);
  EXPECT_DOUBLE_EQ(F::Map(6.0, 2.0, 6.0, mode), 1.0);
  EXPECT_DOUBLE_EQ(F::Map(6.5, 2.0, 6.0, mode), 0.0);
}

TEST(WindowLevel, FilterMapsEveryVoxelByTheFormulaInBothModes)
{
  const auto ramp = Ramp(); // values 0, 2, 4, 6, 8
  for (auto mode : { WindowLevelEnums::Mode::Clamp, WindowLevelEnums::Mode::ZeroOutside })
  {
    auto f = WindowLevelImageFilter<VolumeType>::New();
    f->SetInput(ramp);
    f->SetWindowLevel(4.0, 4.0); // [2, 6]
    f->SetMode(mode);
    f->Update();
    const double expected[5] = { 0.0, 0.0, 0.5, 1.0, mode == WindowLevelEnums::Mode::Clamp ? 1.0 : 0.0 };
    for (long i = 0; i < 5; ++i)
      EXPECT_DOUBLE_EQ(f->GetOutput()->GetPixel({ { i, 1, 2 } }), expected[i]) << mode << " i=" << i;
  }
}

TEST(WindowLevel, EmptyWindowIsRefused)
{
  auto f = WindowLevelImageFilter<itk::Image<float, 2>>::New();
  auto slice = itk::Image<float, 2>::New();
  itk::Image<float, 2>::RegionType region;
  region.SetSize({ { 2, 2 } });
  slice->SetRegions(region);
  slice->Allocate();
  f->SetInput(slice);
  f->SetLower(3.0);
  f->SetUpper(3.0);
  EXPECT_THROW(f->Update(), itk::ExceptionObject);
}

TEST(GradientWeighting, MatchesTheHandComputedRamp)
{
  // N(reference) = i / 4; |grad| = 1, 2, 2, 2, 1 -> N = 0, 1, 1, 1, 0; out = (1-w) i/4 + w N.
  auto f = GradientWeightingImageFilter::New();
  f->SetReferenceImage(Ramp());
  f->SetWeight(0.25);
  f->SetSigmaMm(0.0);
  f->Update();
  const double gradientTerm[5] = { 0, 1, 1, 1, 0 };
  for (long i = 0; i < 5; ++i)
    EXPECT_NEAR(f->GetOutput()->GetPixel({ { i, 1, 1 } }), 0.75 * i / 4.0 + 0.25 * gradientTerm[i], 1e-6) << i;
  EXPECT_NEAR(f->GetGradientMaximum(), 2.0, 1e-6);
}

TEST(GradientWeighting, UsesTheValueImageAsGivenAndWeightZeroIsTheNormalisedReference)
{
  auto value = Ramp();
  value->FillBuffer(0.5f);
  auto f = GradientWeightingImageFilter::New();
  f->SetReferenceImage(Ramp());
  f->SetValueImage(value);
  f->SetWeight(0.5);
  f->SetSigmaMm(0.0);
  f->Update();
  EXPECT_NEAR(f->GetOutput()->GetPixel({ { 2, 0, 0 } }), 0.5 * 0.5 + 0.5 * 1.0, 1e-6);
  EXPECT_NEAR(f->GetOutput()->GetPixel({ { 0, 0, 0 } }), 0.5 * 0.5 + 0.0, 1e-6);

  auto g = GradientWeightingImageFilter::New();
  g->SetReferenceImage(Ramp());
  g->SetWeight(0.0);
  g->SetSigmaMm(1.0);
  g->Update();
  for (long i = 0; i < 5; ++i)
    EXPECT_NEAR(g->GetOutput()->GetPixel({ { i, 2, 2 } }), i / 4.0, 1e-6);
}
