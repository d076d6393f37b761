// Properties of the simulated FDG-PET built from Debian's mricron-data (ch2bet + AAL).
#include "depvrSimulatedPET.h"
#include "depvrVolumeIO.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <cmath>
#include <sys/stat.h>
#include <vector>

using namespace depvr;

namespace
{
const std::string kTemplates = "/usr/share/mricron/templates";

bool
Installed()
{
  struct stat st;
  return ::stat((kTemplates + "/ch2bet.nii.gz").c_str(), &st) == 0 &&
         ::stat((kTemplates + "/aal.nii.gz").c_str(), &st) == 0;
}

class SimulatedPETOnCh2 : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite()
  {
    if (!Installed())
      return;
    s_MRI = ReadVolume(kTemplates + "/ch2bet.nii.gz");
    s_Atlas = ReadVolume(kTemplates + "/aal.nii.gz");
    s_Simulation = SimulatedPET::New();
    s_Simulation->SetMRI(s_MRI);
    s_Simulation->SetAtlas(s_Atlas);
    s_Simulation->Generate();
    s_Interpolator = itk::LinearInterpolateImageFunction<VolumeType, double>::New();
    s_Interpolator->SetInputImage(s_Simulation->GetPET());
  }
  static void
  TearDownTestSuite()
  {
    s_Simulation = nullptr;
    s_Interpolator = nullptr;
  }
  void
  SetUp() override
  {
    if (!Installed())
      GTEST_SKIP() << "mricron-data is not installed (scripts/install-deps.sh installs it)";
  }
  /** The PET at the image of an MRI point under the true transform. */
  static double
  PETAt(const itk::Point<double, 3> & mriPoint)
  {
    const auto q = s_Simulation->GetTrueTransform()->TransformPoint(mriPoint);
    return s_Interpolator->IsInsideBuffer(q) ? s_Interpolator->Evaluate(q) : 0.0;
  }
  /** Mean PET over the brain voxels of the MRI for which select(label, point) holds. */
  template <typename F>
  static double
  MeanOver(F select, unsigned int stride = 2)
  {
    double sum = 0.0;
    std::size_t n = 0;
    const auto region = s_MRI->GetLargestPossibleRegion();
    for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(s_Atlas, region); !it.IsAtEnd(); ++it)
    {
      const auto & i = it.GetIndex();
      if (i[0] % stride || i[1] % stride || i[2] % stride || !(s_MRI->GetPixel(i) > 0))
        continue;
      VolumeType::PointType x;
      s_MRI->TransformIndexToPhysicalPoint(i, x);
      if (select(static_cast<int>(std::lround(it.Get())), x))
      {
        sum += PETAt(x);
        ++n;
      }
    }
    return n ? sum / static_cast<double>(n) : 0.0;
  }
  static VolumeType::Pointer s_MRI, s_Atlas;
  static SimulatedPET::Pointer s_Simulation;
  static itk::LinearInterpolateImageFunction<VolumeType, double>::Pointer s_Interpolator;
};
VolumeType::Pointer SimulatedPETOnCh2::s_MRI, SimulatedPETOnCh2::s_Atlas;
SimulatedPET::Pointer SimulatedPETOnCh2::s_Simulation;
itk::LinearInterpolateImageFunction<VolumeType, double>::Pointer SimulatedPETOnCh2::s_Interpolator;
} // namespace

TEST_F(SimulatedPETOnCh2, HasTwoMillimetreVoxelsAndAKnownMisalignment)
{
  const auto * pet = s_Simulation->GetPET();
  for (int a = 0; a < 3; ++a)
    EXPECT_DOUBLE_EQ(pet->GetSpacing()[a], 2.0);
  const auto * t = s_Simulation->GetTrueTransform();
  EXPECT_NEAR(t->GetAngleX(), 3.0 * 3.14159265358979 / 180.0, 1e-9);
  EXPECT_NEAR(t->GetTranslation()[0], 6.0, 1e-12);
}

TEST_F(SimulatedPETOnCh2, HotSpotsAreHotterThanTheirSurroundings)
{
  for (const auto & spot : { s_Simulation->GetDeepHotSpot(), s_Simulation->GetSuperficialHotSpot() })
  {
    const double centre = PETAt(spot);
    const double shell = MeanOver([&](int, const itk::Point<double, 3> & x) {
      const double d = x.EuclideanDistanceTo(spot);
      return d > 15.0 && d < 25.0;
    });
    EXPECT_GT(centre, 1.5 * shell) << spot;
  }
}

TEST_F(SimulatedPETOnCh2, HypometabolicTemporalLobeIsLowerThanTheOtherSide)
{
  const double left = MeanOver([](int label, const itk::Point<double, 3> &) {
    return SimulatedPET::IsLateralTemporal(label) && label % 2 == 1;
  });
  const double right = MeanOver([](int label, const itk::Point<double, 3> &) {
    return SimulatedPET::IsLateralTemporal(label) && label % 2 == 0;
  });
  EXPECT_LT(left, 0.85 * right) << "left " << left << ", right " << right;
  // Grey matter above white matter: cortex (labels) against the unlabelled brightest T1 voxels.
  const double cortex = MeanOver([](int label, const itk::Point<double, 3> &) { return label >= 1 && label <= 70; });
  const double white = MeanOver([](int label, const itk::Point<double, 3> & x) {
    return label == 0 && s_MRI->GetPixel(s_MRI->TransformPhysicalPointToIndex(x)) > 115;
  });
  EXPECT_GT(cortex, 1.3 * white) << "cortex " << cortex << ", white " << white;
}

// A PET as a scanner writes it: noise over the whole field of view (negative values kept), its own
// grid (RAS axes tilted by 10 degrees, 3 mm voxels, an axial field of view of 120 mm) and Bq/ml.
TEST_F(SimulatedPETOnCh2, ScannerLikePETHasNoiseEverywhereItsOwnGridAndUnits)
{
  auto scanner = SimulatedPET::New();
  scanner->SetMRI(s_MRI);
  scanner->SetAtlas(s_Atlas);
  scanner->SetScannerNoise(true);
  scanner->SetBackgroundNoise(0.3);
  scanner->SetOrientation("RAS");
  scanner->SetObliqueDegrees(10.0);
  scanner->SetVoxelSizeMm(3.0);
  scanner->SetAxialFieldOfViewMm(120.0);
  scanner->SetUnitScale(SimulatedPET::kBecquerelPerUptake);
  scanner->Generate();
  const VolumeType::Pointer pet = scanner->GetPET(); // kept: Generate() makes a new one
  const auto d = pet->GetDirection();
  const double c = std::cos(10.0 * 3.14159265358979 / 180.0), s = std::sin(10.0 * 3.14159265358979 / 180.0);
  // RAS: the first axis points right (-x), the second anterior (-y), the third superior; then the
  // tilt about the first.
  EXPECT_NEAR(d(0, 0), -1.0, 1e-12);
  EXPECT_NEAR(d(1, 1), -c, 1e-12);
  EXPECT_NEAR(d(2, 1), s, 1e-12);
  EXPECT_NEAR(d(1, 2), s, 1e-12);
  EXPECT_NEAR(d(2, 2), c, 1e-12);
  EXPECT_DOUBLE_EQ(pet->GetSpacing()[0], 3.0);
  // The axial field of view: the third axis (nearly superior) spans at most 120 mm.
  EXPECT_LE((pet->GetLargestPossibleRegion().GetSize()[2] - 1) * 3.0, 123.0);
  // Noise outside the head: the voxels whose point maps outside the MRI's domain hold noise only,
  // of standard deviation 0.3 uptake units = 300 Bq/ml, about 0, with negative values.
  const auto inverse = SimulatedPET::TransformType::New();
  scanner->GetTrueTransform()->GetInverse(inverse);
  double sum = 0.0, squares = 0.0;
  std::size_t n = 0, negative = 0;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(pet, pet->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    VolumeType::PointType q;
    pet->TransformIndexToPhysicalPoint(it.GetIndex(), q);
    VolumeType::IndexType i;
    if (s_MRI->TransformPhysicalPointToIndex(inverse->TransformPoint(q), i))
      continue;
    sum += it.Get();
    squares += static_cast<double>(it.Get()) * it.Get();
    negative += it.Get() < 0.0f;
    ++n;
  }
  ASSERT_GT(n, 10000u);
  const double mean = sum / n, sd = std::sqrt(squares / n - mean * mean);
  EXPECT_NEAR(sd, 300.0, 15.0);
  EXPECT_NEAR(mean, 0.0, 5.0 * 300.0 / std::sqrt(static_cast<double>(n)));
  EXPECT_GT(negative, n / 3);
  // Bq/ml: the same PET in uptake units (same seed, same noise) times 1000, voxel by voxel.
  scanner->SetUnitScale(1.0);
  scanner->Generate();
  const float * bq = pet->GetBufferPointer();
  const float * uptake = scanner->GetPET()->GetBufferPointer();
  ASSERT_NE(bq, uptake);
  const std::size_t voxels = pet->GetLargestPossibleRegion().GetNumberOfPixels();
  ASSERT_EQ(voxels, scanner->GetPET()->GetLargestPossibleRegion().GetNumberOfPixels());
  std::size_t off = 0;
  for (std::size_t k = 0; k < voxels; ++k)
    off += std::abs(bq[k] - 1000.0 * uptake[k]) > 1e-4 * std::max(1.0, std::abs(1000.0 * uptake[k]));
  EXPECT_EQ(off, 0u);
}

// Issue 25: a hypometabolic sphere changes the uptake inside it only, and there linearly in its
// fraction (the tissue mixture is fixed by the T1: v = c + fGrey * g * F), with F = 1 the baseline.
TEST_F(SimulatedPETOnCh2, HypometabolicSphereScalesUptakeInsideItOnly)
{
  itk::Point<double, 3> centre;
  centre[0] = 40.0; // left frontal cortex, away from both hot spots
  centre[1] = -30.0;
  centre[2] = 30.0;
  const double radius = 15.0;
  std::vector<VolumeType::Pointer> uptakes;
  for (double fraction : { 1.0, 0.0, 0.5 })
  {
    auto s = SimulatedPET::New();
    s->SetMRI(s_MRI);
    s->SetAtlas(s_Atlas);
    s->SetFWHMMm(0.0);
    s->SetVoxelSizeMm(6.0);
    s->SetNoiseLevel(0.0);
    if (fraction < 1.0)
      s->AddHypometabolicSphere({ centre, radius, fraction });
    s->Generate();
    uptakes.push_back(s->GetUptake());
  }
  const float *base = s_Simulation->GetUptake()->GetBufferPointer(), *one = uptakes[0]->GetBufferPointer();
  const float *zero = uptakes[1]->GetBufferPointer(), *half = uptakes[2]->GetBufferPointer();
  std::size_t inside = 0, lowered = 0, outsideChanged = 0, notLinear = 0, baselineChanged = 0;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(s_MRI, s_MRI->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto k = s_MRI->ComputeOffset(it.GetIndex());
    baselineChanged += one[k] != base[k];
    VolumeType::PointType x;
    s_MRI->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (x.EuclideanDistanceTo(centre) > radius)
    {
      outsideChanged += zero[k] != one[k] || half[k] != one[k];
      continue;
    }
    ++inside;
    lowered += half[k] < one[k] - 0.5f;
    notLinear += std::abs(half[k] - 0.5 * (zero[k] + one[k])) > 1e-4 * std::max(1.0f, one[k]);
  }
  EXPECT_EQ(baselineChanged, 0u);
  EXPECT_EQ(outsideChanged, 0u);
  EXPECT_EQ(notLinear, 0u);
  ASSERT_GT(inside, 10000u);
  EXPECT_GT(lowered, inside / 3) << "of " << inside;
}

// Issue 19: asking for dynamic frames leaves the static PET as it was (bit for bit: same noise
// stream); the frames are on its grid, each with its own noise; bad durations throw.
TEST_F(SimulatedPETOnCh2, DynamicFramesLeaveTheStaticPETAndHaveTheirOwnNoise)
{
  auto dynamic = SimulatedPET::New();
  dynamic->SetMRI(s_MRI);
  dynamic->SetAtlas(s_Atlas);
  dynamic->SetFrameDurations({ 600.0, 600.0 });
  dynamic->Generate();
  const auto * a = s_Simulation->GetPET();
  const auto * b = dynamic->GetPET();
  const std::size_t n = a->GetLargestPossibleRegion().GetNumberOfPixels();
  ASSERT_EQ(b->GetLargestPossibleRegion().GetNumberOfPixels(), n);
  EXPECT_TRUE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer()));
  ASSERT_EQ(dynamic->GetFrames().size(), 2u);
  EXPECT_DOUBLE_EQ(dynamic->FrameStart(1), 600.0);
  EXPECT_DOUBLE_EQ(dynamic->FrameMidTime(1), 900.0);
  for (const auto & f : dynamic->GetFrames())
  {
    EXPECT_EQ(f->GetLargestPossibleRegion(), b->GetLargestPossibleRegion());
    EXPECT_LT(f->GetOrigin().EuclideanDistanceTo(b->GetOrigin()), 1e-9);
  }
  // The noise of each frame (noisy minus noise-free) is uncorrelated with the other frame's and
  // with the static PET's.
  auto clean = SimulatedPET::New();
  clean->SetMRI(s_MRI);
  clean->SetAtlas(s_Atlas);
  clean->SetNoiseLevel(0.0);
  clean->SetFrameDurations({ 600.0, 600.0 });
  clean->Generate();
  const auto residual = [n](const VolumeType * noisy, const VolumeType * free) {
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i)
      r[i] = noisy->GetBufferPointer()[i] - free->GetBufferPointer()[i];
    return r;
  };
  const auto correlation = [](const std::vector<double> & x, const std::vector<double> & y) {
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
    {
      sx += x[i];
      sy += y[i];
      sxx += x[i] * x[i];
      syy += y[i] * y[i];
      sxy += x[i] * y[i];
    }
    const double m = static_cast<double>(x.size());
    return (sxy - sx * sy / m) / std::sqrt((sxx - sx * sx / m) * (syy - sy * sy / m));
  };
  const auto r0 = residual(dynamic->GetFrames()[0], clean->GetFrames()[0]);
  const auto r1 = residual(dynamic->GetFrames()[1], clean->GetFrames()[1]);
  const auto rs = residual(b, clean->GetPET());
  EXPECT_GT(correlation(r0, r0), 0.999); // the residuals are not zero
  EXPECT_LT(std::abs(correlation(r0, r1)), 0.02);
  EXPECT_LT(std::abs(correlation(r0, rs)), 0.02);
  EXPECT_LT(std::abs(correlation(r1, rs)), 0.02);
  auto bad = SimulatedPET::New();
  bad->SetMRI(s_MRI);
  bad->SetAtlas(s_Atlas);
  bad->SetFrameDurations({ 60.0, 0.0 });
  EXPECT_THROW(bad->Generate(), itk::ExceptionObject);
  bad->SetFrameDurations({ std::nan("") });
  EXPECT_THROW(bad->Generate(), itk::ExceptionObject);
}
