// Rigid registration, resampling, target registration error, and rendering a dependent on its own
// grid (through a transform) against rendering it resampled onto the reference grid.
#include "depvrDependentRenderingImageFilter.h"
#include "depvrOutlierMask.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrResampleVolume.h"
#include "depvrRigidRegistration.h"
#include "depvrSigmoidTransferFunction.h"
#include "depvrTargetRegistrationError.h"
#include "itkAffineTransform.h"
#include "itkEuler3DTransform.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "gtest/gtest.h"
#include <cmath>
#include <functional>
#include <limits>
#include <random>

using namespace depvr;

namespace
{
constexpr double kPi = 3.14159265358979323846;

double
Smoothstep(double d, double width) // 1 inside (d < 0), 0 outside, smooth over width mm
{
  const double t = std::min(1.0, std::max(0.0, 0.5 - d / width));
  return t * t * (3.0 - 2.0 * t);
}

double
Ellipsoid(const itk::Point<double, 3> & x, double cx, double cy, double cz, double a, double b, double c)
{
  const double u = (x[0] - cx) / a, v = (x[1] - cy) / b, w = (x[2] - cz) / c;
  // Signed distance, approximately, in mm (scaled by the smallest semi-axis).
  return (std::sqrt(u * u + v * v + w * w) - 1.0) * std::min(a, std::min(b, c));
}

/** A "head": a soft ellipsoid with three inner structures of different intensities. */
double
Anatomy(const itk::Point<double, 3> & x)
{
  const double head = Smoothstep(Ellipsoid(x, 0, 0, 0, 50, 60, 45), 3.0);
  double v = 0.3 * head;
  v += 0.7 * Smoothstep(Ellipsoid(x, 20, 10, 5, 15, 15, 15), 3.0);
  v += 0.4 * Smoothstep(Ellipsoid(x, -15, -20, -10, 10, 20, 8), 3.0);
  v += 0.2 * Smoothstep(Ellipsoid(x, 0, 30, 20, 8, 8, 8), 3.0);
  return v;
}

/** The other modality: inverted contrast inside the head, dark outside. */
double
OtherModality(const itk::Point<double, 3> & x)
{
  const double head = Smoothstep(Ellipsoid(x, 0, 0, 0, 50, 60, 45), 3.0);
  return head * (1.3 - Anatomy(x));
}

VolumeType::Pointer
Grid(std::array<unsigned long, 3> size, double spacing, double angleZ, std::array<double, 3> origin)
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  region.SetSize({ { size[0], size[1], size[2] } });
  v->SetRegions(region);
  VolumeType::SpacingType s;
  s.Fill(spacing);
  v->SetSpacing(s);
  VolumeType::DirectionType d;
  d.SetIdentity();
  d(0, 0) = std::cos(angleZ), d(0, 1) = -std::sin(angleZ);
  d(1, 0) = std::sin(angleZ), d(1, 1) = std::cos(angleZ);
  v->SetDirection(d);
  VolumeType::PointType o;
  for (int a = 0; a < 3; ++a)
    o[a] = origin[a];
  v->SetOrigin(o);
  v->Allocate();
  return v;
}

template <typename F>
void
Fill(VolumeType * v, F f)
{
  itk::ImageRegionIteratorWithIndex<VolumeType> it(v, v->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    VolumeType::PointType x;
    v->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    it.Set(static_cast<float>(f(x)));
  }
}

using EulerType = itk::Euler3DTransform<double>;

EulerType::Pointer
KnownTransform()
{
  auto t = EulerType::New();
  t->SetRotation(5 * kPi / 180, -3 * kPi / 180, 8 * kPi / 180);
  EulerType::OutputVectorType shift;
  shift[0] = 4, shift[1] = -6, shift[2] = 3;
  t->SetTranslation(shift);
  return t;
}

struct Pair
{
  VolumeType::Pointer Fixed, Moving;
  EulerType::Pointer Truth;
};

/** Fixed: the anatomy on a 2 mm grid. Moving: the other modality seen through T (moving(q) =
 * other(T^-1(q))), on a rotated 3 mm grid, blurred by a 3 mm Gaussian (isotropic, so blurring
 * after the rigid motion equals blurring before it). */
Pair
MultiModalPair()
{
  Pair p;
  p.Truth = KnownTransform();
  auto inverse = EulerType::New();
  p.Truth->GetInverse(inverse);
  p.Fixed = Grid({ { 60, 70, 56 } }, 2.0, 0.0, { { -59, -69, -55 } });
  Fill(p.Fixed, Anatomy);
  auto moving = Grid({ { 46, 52, 40 } }, 3.0, 0.15, { { -62, -80, -58 } });
  Fill(moving, [&](const itk::Point<double, 3> & q) { return OtherModality(inverse->TransformPoint(q)); });
  auto blur = itk::SmoothingRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
  blur->SetInput(moving);
  blur->SetSigma(3.0);
  blur->Update();
  p.Moving = blur->GetOutput();
  return p;
}
} // namespace

// A region whose moving intensity does not follow the fixed image's classes (a constant there,
// as a hypometabolic lobe's uptake is lower whatever the tissue) has pairs that are unlikely in
// the joint histogram; with its share of the mask as the fraction, the outlier mask excludes that
// region and not the noise elsewhere.
TEST(OutlierMask, ExcludesTheRegionWhoseIntensitiesDoNotFollowTheFixedClassesAndNotTheNoise)
{
  auto fixed = Grid({ { 60, 70, 56 } }, 2.0, 0.0, { { -59, -69, -55 } });
  Fill(fixed, Anatomy);
  itk::Point<double, 3> centre;
  centre[0] = -20, centre[1] = 15, centre[2] = 0;
  const double radius = 20.0;
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.03);
  auto moving = Grid({ { 60, 70, 56 } }, 2.0, 0.0, { { -59, -69, -55 } });
  Fill(moving, [&](const itk::Point<double, 3> & x) {
    const double head = Smoothstep(Ellipsoid(x, 0, 0, 0, 50, 60, 45), 3.0);
    const double outlier = x.EuclideanDistanceTo(centre) < radius ? 0.5 * head : OtherModality(x);
    return outlier + noise(random);
  });
  const ForegroundMask mask = ComputeForegroundMask(fixed);
  auto identity = EulerType::New();
  // The sphere's share of the voxels evaluated (all of the mask's: the grids are the same).
  std::size_t inMask = 0, inSphere = 0;
  itk::ImageRegionIteratorWithIndex<VolumeType> it(fixed, fixed->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    VolumeType::PointType x;
    fixed->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (!mask.Object->IsInsideInWorldSpace(x))
      continue;
    ++inMask;
    inSphere += x.EuclideanDistanceTo(centre) < radius ? 1 : 0;
  }
  const double fraction = static_cast<double>(inSphere) / static_cast<double>(inMask);
  ASSERT_GT(fraction, 0.02);
  const OutlierMask outliers = ComputeOutlierMask(fixed, moving, mask, identity, 50, fraction, 4.0);
  EXPECT_EQ(outliers.Voxels, inMask);
  EXPECT_NEAR(static_cast<double>(outliers.Excluded), static_cast<double>(inSphere), 0.01 * inSphere + 2);
  EXPECT_LT(outliers.MeanExcludedPMI, outliers.MeanPMI);
  // Excluded voxels near the sphere (within 4 mm of it); the sphere's core (4 mm inside) excluded.
  std::size_t excluded = 0, excludedNear = 0, core = 0, coreExcluded = 0;
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
  {
    VolumeType::PointType x;
    fixed->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (!mask.Object->IsInsideInWorldSpace(x))
      continue;
    const bool kept = outliers.Mask.Object->IsInsideInWorldSpace(x);
    const double d = x.EuclideanDistanceTo(centre);
    excluded += kept ? 0 : 1;
    excludedNear += !kept && d < radius + 4.0 ? 1 : 0;
    core += d < radius - 4.0 ? 1 : 0;
    coreExcluded += !kept && d < radius - 4.0 ? 1 : 0;
  }
  EXPECT_EQ(excluded, outliers.Excluded);
  EXPECT_GT(static_cast<double>(excludedNear), 0.9 * static_cast<double>(excluded));
  EXPECT_GT(static_cast<double>(coreExcluded), 0.9 * static_cast<double>(core));
}

// Anisotropic voxels get a stride per axis: 0.5 x 0.5 x 3 mm in 12 slices keeps all 12 analysis
// slices (one stride from the finest spacing left 3, and ITK's recursive Gaussian threw for fewer
// than 4, so `register` failed where it had worked before the rejection); a volume too thin to
// smooth is skipped, nothing evaluated or excluded, instead of throwing.
TEST(OutlierMask, AnisotropicAndThinFixedVolumesAreAnalysedPerAxisOrSkipped)
{
  auto make = [](std::array<unsigned long, 3> size, std::array<double, 3> spacing) {
    auto v = Grid(size, 1.0, 0.0, { { 0, 0, 0 } });
    VolumeType::SpacingType s;
    for (unsigned int a = 0; a < 3; ++a)
      s[a] = spacing[a];
    v->SetSpacing(s);
    VolumeType::PointType o;
    for (unsigned int a = 0; a < 3; ++a)
      o[a] = -0.5 * spacing[a] * static_cast<double>(size[a] - 1);
    v->SetOrigin(o);
    Fill(v, [](const itk::Point<double, 3> & x) { return Anatomy(x) + 0.01 * std::sin(x[0] + x[1] + x[2]); });
    return v;
  };
  auto identity = EulerType::New();
  const auto fixed = make({ { 200, 240, 12 } }, { { 0.5, 0.5, 3.0 } });
  const ForegroundMask mask = ComputeForegroundMask(fixed);
  OutlierMask outliers;
  ASSERT_NO_THROW(outliers = ComputeOutlierMask(fixed, fixed, mask, identity, 50, 0.1, 4.0));
  // Every 4th voxel across, every slice: the mask's voxels on that grid, all of them evaluated.
  std::size_t expected = 0;
  itk::ImageRegionIteratorWithIndex<VolumeType> it(fixed, fixed->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    if (i[0] % 4 != 0 || i[1] % 4 != 0)
      continue;
    VolumeType::PointType x;
    fixed->TransformIndexToPhysicalPoint(i, x);
    expected += mask.Object->IsInsideInWorldSpace(x) ? 1 : 0;
  }
  ASSERT_GT(expected, 0u);
  EXPECT_EQ(outliers.Voxels, expected);
  EXPECT_GT(outliers.Excluded, 0u);

  const auto thin = make({ { 40, 40, 3 } }, { { 2.0, 2.0, 2.0 } });
  OutlierMask none;
  ASSERT_NO_THROW(none = ComputeOutlierMask(thin, thin, ComputeForegroundMask(thin), identity, 50, 0.1, 4.0));
  EXPECT_EQ(none.Voxels, 0u);
  EXPECT_EQ(none.Excluded, 0u);
}

// A library caller is not behind the command line's checks: settings that ITK would fail on deep
// inside (0 bins), that would exclude nearly every voxel, or that overflow a shift by the level
// count are refused by Update with an ITK exception before any work.
TEST(RigidRegistration, UpdateRefusesSettingsTheCommandLineWouldRefuse)
{
  auto fixed = Grid({ { 16, 16, 16 } }, 2.0, 0.0, { { -15, -15, -15 } });
  Fill(fixed, Anatomy);
  const std::vector<std::function<void(RigidRegistration *)>> bad = {
    [](RigidRegistration * r) { r->SetNumberOfHistogramBins(0); },
    [](RigidRegistration * r) { r->SetOutlierBins(0); },
    [](RigidRegistration * r) { r->SetOutlierFraction(1.0); },
    [](RigidRegistration * r) { r->SetOutlierFraction(std::numeric_limits<double>::quiet_NaN()); },
    [](RigidRegistration * r) { r->SetOutlierSigmaMm(0.0); },
    [](RigidRegistration * r) {
      r->SetShrinkFactors(std::vector<unsigned int>(40, 1));
      r->SetSmoothingSigmasMm(std::vector<double>(40, 0.0));
    },
    [](RigidRegistration * r) {
      r->SetShrinkFactors({ 2, 0 });
      r->SetSmoothingSigmasMm({ 1.0, 0.0 });
    },
  };
  for (std::size_t k = 0; k < bad.size(); ++k)
  {
    auto r = RigidRegistration::New();
    r->SetFixedImage(fixed);
    r->SetMovingImage(fixed);
    bad[k](r);
    EXPECT_THROW(r->Update(), itk::ExceptionObject) << "case " << k;
  }
}

TEST(RigidRegistration, RecoversAKnownTransformOfAMultiModalPairWithinHalfAMillimetre)
{
  const Pair p = MultiModalPair();
  auto registration = RigidRegistration::New();
  registration->SetFixedImage(p.Fixed);
  registration->SetMovingImage(p.Moving);
  registration->Update();
  const auto tre = ComputeTargetRegistrationError(registration->GetTransform(), p.Truth, p.Fixed, 2);
  const auto before = ComputeTargetRegistrationError(registration->GetInitialTransform(), p.Truth, p.Fixed, 2);
  ASSERT_GT(tre.Points, 5000u);
  EXPECT_GT(before.Mean, 3.0); // the problem is not solved by the initialisation alone
  EXPECT_LE(tre.Mean, 0.5) << "max " << tre.Maximum << ", before " << before.Mean;
  // The three levels of the pyramid and the finest level's run without the outliers.
  ASSERT_EQ(registration->GetLevelReports().size(), 4u);
  EXPECT_EQ(registration->GetLevelReports().back().ShrinkFactor, 1u);
  EXPECT_GT(registration->GetOutlierExcluded(), 0u);
  EXPECT_LT(registration->GetFinalMetricValue(), 0.0); // negated mutual information
}

// NaN and infinite voxels (a PET masked with NaN outside the head, a broken voxel) made VNL
// abort the process in the moments initialisation; they now read as the background and the
// registration lands as without them.
TEST(RigidRegistration, NaNAndInfiniteVoxelsReadAsBackgroundAndTheTransformIsStillRecovered)
{
  const Pair p = MultiModalPair();
  // NaN over the first two slices (background) and +-Inf at a few voxels anywhere.
  auto withHoles = [](const VolumeType * image, std::size_t every) {
    auto copy = VolumeType::New();
    copy->CopyInformation(image);
    copy->SetRegions(image->GetBufferedRegion());
    copy->Allocate();
    const auto size = image->GetBufferedRegion().GetSize();
    const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
    const std::size_t slices = 2 * size[0] * size[1];
    std::size_t holes = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      float v = image->GetBufferPointer()[i];
      if (i < slices)
        v = std::numeric_limits<float>::quiet_NaN();
      else if (i % every == 0)
        v = (i / every) % 2 ? HUGE_VALF : -HUGE_VALF;
      holes += std::isfinite(v) ? 0 : 1;
      copy->GetBufferPointer()[i] = v;
    }
    return std::make_pair(copy, holes);
  };
  const auto fixed = withHoles(p.Fixed, 40009);
  const auto moving = withHoles(p.Moving, 20011);
  auto registration = RigidRegistration::New();
  registration->SetFixedImage(fixed.first);
  registration->SetMovingImage(moving.first);
  ASSERT_NO_THROW(registration->Update());
  EXPECT_EQ(registration->GetFixedNonFiniteVoxels(), fixed.second);
  EXPECT_EQ(registration->GetMovingNonFiniteVoxels(), moving.second);
  const auto tre = ComputeTargetRegistrationError(registration->GetTransform(), p.Truth, p.Fixed, 2);
  EXPECT_LE(tre.Mean, 0.5) << "max " << tre.Maximum; // as without the holes
  for (double q : registration->GetTransform()->GetParameters())
    EXPECT_TRUE(std::isfinite(q));
}

TEST(RigidRegistration, SameInputsGiveTheSameTransform)
{
  const Pair p = MultiModalPair();
  std::vector<double> parameters[2];
  for (auto & result : parameters)
  {
    auto registration = RigidRegistration::New();
    registration->SetFixedImage(p.Fixed);
    registration->SetMovingImage(p.Moving);
    registration->SetShrinkFactors({ 4, 2 });
    registration->SetSmoothingSigmasMm({ 2.0, 1.0 });
    registration->Update();
    const auto & q = registration->GetTransform()->GetParameters();
    result.assign(q.begin(), q.end());
  }
  // Equal up to the summation order of the metric's per-thread accumulators.
  ASSERT_EQ(parameters[0].size(), parameters[1].size());
  for (std::size_t k = 0; k < parameters[0].size(); ++k)
    EXPECT_NEAR(parameters[0][k], parameters[1][k], 1e-9) << k;
}

// Issue 19: the fixed image is blurred to the PET's resolution for the metric only: the masks
// and the moments initialisation are those of the sharp fixed image, whatever the FWHM, and the
// metric, which compares the blurred fixed image, differs.
TEST(RigidRegistration, TheFixedBlurChangesTheMetricButNotTheMasksOrTheStart)
{
  const Pair p = MultiModalPair();
  RigidRegistration::Pointer r[2];
  const double fwhm[2] = { 0.0, 6.0 };
  for (int k = 0; k < 2; ++k)
  {
    r[k] = RigidRegistration::New();
    r[k]->SetFixedImage(p.Fixed);
    r[k]->SetMovingImage(p.Moving);
    r[k]->SetFixedFWHMMm(fwhm[k]);
    r[k]->SetRotationSearch(false);
    r[k]->SetShrinkFactors({ 4 });
    r[k]->SetSmoothingSigmasMm({ 0.0 });
    r[k]->SetNumberOfIterations(3);
    r[k]->Update();
  }
  EXPECT_EQ(RigidRegistration::kFixedFWHMDefault, 6.0);
  EXPECT_EQ(r[0]->GetFixedMask().ForegroundVoxels, r[1]->GetFixedMask().ForegroundVoxels);
  EXPECT_EQ(r[0]->GetFixedMask().Threshold, r[1]->GetFixedMask().Threshold);
  const auto & a = r[0]->GetInitialTransform()->GetParameters();
  const auto & b = r[1]->GetInitialTransform()->GetParameters();
  for (unsigned int i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_GT(std::abs(r[0]->GetFinalMetricValue() - r[1]->GetFinalMetricValue()), 1e-3);
}

// Issue 19: background noise over the whole field of view (a reconstructed PET) neither pulls
// the centre of mass the initialisation starts from nor enters the metric.
TEST(ForegroundMask, CentreOfMassIsTheObjectsDespiteANoisyBackgroundThatPullsTheWholeImages)
{
  auto v = Grid({ { 60, 60, 60 } }, 2.0, 0.0, { { -59, -59, -59 } });
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.03);
  const itk::Point<double, 3> centre(std::array<double, 3>{ { 15.0, -10.0, 5.0 } }.data());
  // An object of 5% of the voxels (the background estimate needs its values above the background's).
  Fill(v, [&](const itk::Point<double, 3> & x) {
    return (x.EuclideanDistanceTo(centre) <= 28.0 ? 1.0 : 0.1) + noise(random);
  });
  // The naive reference: the intensity centroid of the whole image, near the grid's centre.
  double sum[3] = { 0, 0, 0 }, weight = 0;
  itk::ImageRegionIteratorWithIndex<VolumeType> it(v, v->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) {
    VolumeType::PointType x;
    v->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    for (int a = 0; a < 3; ++a)
      sum[a] += it.Get() * x[a];
    weight += it.Get();
  }
  itk::Point<double, 3> naive;
  for (int a = 0; a < 3; ++a)
    naive[a] = sum[a] / weight;
  ASSERT_GT(naive.EuclideanDistanceTo(centre), 10.0); // what the whole image's moments would start from

  const ForegroundMask m = ComputeForegroundMask(v);
  EXPECT_LT(m.CentreOfMass.EuclideanDistanceTo(centre), 0.5);
  const double sphereVoxels = 4.0 / 3.0 * kPi * 28.0 * 28.0 * 28.0 / 8.0;
  EXPECT_NEAR(static_cast<double>(m.ForegroundVoxels), sphereVoxels, 0.1 * sphereVoxels);
  EXPECT_TRUE(m.Object->IsInsideInWorldSpace(centre));
  itk::Point<double, 3> edge = centre; // just outside the sphere: inside the dilated mask
  edge[0] += 30.0;
  EXPECT_TRUE(m.Object->IsInsideInWorldSpace(edge));
  itk::Point<double, 3> far(std::array<double, 3>{ { -50.0, 50.0, -50.0 } }.data());
  EXPECT_FALSE(m.Object->IsInsideInWorldSpace(far));
  EXPECT_LT(m.InsideFraction, 0.2);
}

/** The multi-modal pair's moving volume on a field of view 60 mm longer towards -z, with a
 * background level and Gaussian noise over all of it (negative values allowed). */
VolumeType::Pointer
NoisyExtendedMoving(const EulerType * truth)
{
  auto inverse = EulerType::New();
  truth->GetInverse(inverse);
  auto moving = Grid({ { 46, 52, 60 } }, 3.0, 0.15, { { -62, -80, -118 } });
  Fill(moving, [&](const itk::Point<double, 3> & q) { return OtherModality(inverse->TransformPoint(q)); });
  auto blur = itk::SmoothingRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
  blur->SetInput(moving);
  blur->SetSigma(3.0);
  blur->Update();
  VolumeType::Pointer out = blur->GetOutput();
  std::mt19937 random(11);
  std::normal_distribution<float> noise(0.0f, 0.04f);
  itk::ImageRegionIteratorWithIndex<VolumeType> it(out, out->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    it.Set(it.Get() + 0.1f + noise(random));
  return out;
}

TEST(RigidRegistration, RecoversTheTransformOfAPairWithANoisyBackgroundOverALongerFieldOfView)
{
  const Pair p = MultiModalPair();
  auto registration = RigidRegistration::New();
  registration->SetFixedImage(p.Fixed);
  registration->SetMovingImage(NoisyExtendedMoving(p.Truth));
  registration->Update();
  const auto tre = ComputeTargetRegistrationError(registration->GetTransform(), p.Truth, p.Fixed, 2);
  EXPECT_LE(tre.Mean, 0.5) << "max " << tre.Maximum;
  EXPECT_EQ(std::string(registration->GetInitialization()).rfind("foreground moments", 0), 0u);
  EXPECT_GT(registration->GetMovingMask().Threshold, 0.2); // above the background level 0.1 and its noise
}

TEST(RigidRegistration, TheRotationSearchRecoversAThirtyDegreeRotation)
{
  Pair p = MultiModalPair();
  p.Truth->SetRotation(4 * kPi / 180, -3 * kPi / 180, 32 * kPi / 180);
  p.Moving = NoisyExtendedMoving(p.Truth);
  auto registration = RigidRegistration::New();
  registration->SetFixedImage(p.Fixed);
  registration->SetMovingImage(p.Moving);
  registration->Update();
  const auto tre = ComputeTargetRegistrationError(registration->GetTransform(), p.Truth, p.Fixed, 2);
  EXPECT_TRUE(registration->GetRotationSearchUsed())
    << registration->GetInitialMetricValue() << " " << registration->GetRotationSearchBestValue();
  EXPECT_DOUBLE_EQ(registration->GetRotationSearchDegrees()[2], 20.0);
  EXPECT_LE(tre.Mean, 0.5) << "max " << tre.Maximum;
  for (const auto & level : registration->GetLevelReports())
    EXPECT_GT(level.Iterations, 0u);
}

TEST(TargetRegistrationError, IsTheLengthOfATranslationAndZeroForEqualTransforms)
{
  auto mask = Grid({ { 5, 6, 7 } }, 1.5, 0.3, { { 1, 2, 3 } });
  mask->FillBuffer(1.0f);
  auto a = EulerType::New();
  a->SetRotation(0.1, 0.2, 0.3);
  auto b = EulerType::New();
  b->SetFixedParameters(a->GetFixedParameters());
  b->SetParameters(a->GetParameters());
  EXPECT_DOUBLE_EQ(ComputeTargetRegistrationError(a, b, mask, 1).Mean, 0.0);
  EulerType::OutputVectorType shift;
  shift[0] = 3, shift[1] = 4, shift[2] = 0;
  b->SetTranslation(shift);
  const auto e = ComputeTargetRegistrationError(a, b, mask, 1);
  EXPECT_NEAR(e.Mean, 5.0, 1e-9);
  EXPECT_NEAR(e.Maximum, 5.0, 1e-9);
  EXPECT_EQ(e.Points, 5u * 6u * 7u);
}

TEST(ResampleVolume, ATranslationByOneVoxelShiftsTheValues)
{
  auto v = Grid({ { 6, 5, 4 } }, 2.0, 0.0, { { 0, 0, 0 } });
  Fill(v, [](const itk::Point<double, 3> & x) { return x[0] + 10 * x[1] + 100 * x[2]; });
  auto shift = itk::AffineTransform<double, 3>::New();
  itk::AffineTransform<double, 3>::OutputVectorType t;
  t[0] = 2.0, t[1] = 0.0, t[2] = 0.0;
  shift->SetTranslation(t);
  for (auto interpolator : { InterpolationEnums::Interpolator::Linear, InterpolationEnums::Interpolator::Nearest,
                             InterpolationEnums::Interpolator::BSpline })
  {
    const auto out = ResampleVolume(v, v, shift, interpolator);
    VolumeType::IndexType i{ { 2, 3, 1 } }, j{ { 3, 3, 1 } }, last{ { 5, 0, 0 } };
    EXPECT_NEAR(out->GetPixel(i), v->GetPixel(j), 1e-3) << interpolator;
    EXPECT_EQ(out->GetPixel(last), 0.0f) << interpolator; // outside the moving domain
  }
}

TEST(DependentOnItsOwnGrid, RendersLikeTheDependentResampledOntoTheReferenceGrid)
{
  // Reference: the anatomy on its grid. Dependent: a smooth field on a rotated, coarser grid,
  // placed by a rigid transform; or the same field resampled (trilinearly) onto the reference grid.
  auto reference = Grid({ { 60, 70, 56 } }, 2.0, 0.0, { { -59, -69, -55 } });
  Fill(reference, Anatomy);
  const auto truth = KnownTransform();
  auto affine = itk::AffineTransform<double, 3>::New();
  affine->SetMatrix(truth->GetMatrix());
  affine->SetOffset(truth->GetOffset());
  // Large enough to hold the whole moved reference domain: both renderings see the same field.
  auto dependent = Grid({ { 64, 70, 56 } }, 3.0, 0.15, { { -80, -110, -85 } });
  Fill(dependent, [](const itk::Point<double, 3> & q) {
    return 0.5 + 0.4 * std::sin(q[0] / 17.0) * std::cos(q[1] / 23.0) + 0.1 * std::sin(q[2] / 13.0);
  });
  const auto resampled = ResampleVolume(dependent, reference, affine, InterpolationEnums::Interpolator::Linear);

  auto render = [&](const VolumeType * dep, const DependentRenderingImageFilter::TransformType * t) {
    auto camera = Camera::New();
    camera->SetView(CameraEnums::View::Left);
    auto refTF = PiecewiseLinearTransferFunction::New();
    refTF->SetOpacityPoints({ { 0.2, 0.0 }, { 0.6, 0.3 } });
    refTF->SetColorPoints({ { 0.0, { { 1, 1, 1 } } }, { 1.0, { { 1, 1, 1 } } } });
    auto depTF = SigmoidTransferFunction::New();
    depTF->SetOffset(0.5);
    depTF->SetSlope(8.0);
    depTF->SetMaximumOpacity(0.2);
    depTF->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
    auto r = DependentRenderingImageFilter::New();
    r->SetReferenceImage(reference);
    r->SetDependentImage(dep);
    r->SetTransform(t);
    r->SetCamera(camera);
    r->SetReferenceTransferFunction(refTF);
    r->SetDependentTransferFunction(depTF);
    r->SetSize({ { 48, 48 } });
    r->SetStep(1.0);
    r->Update();
    RGBAImageType::Pointer out = r->GetDependentOutput();
    out->DisconnectPipeline();
    return out;
  };
  const auto own = render(dependent, affine);
  const auto onReference = render(resampled, nullptr);
  // Interpolating twice (3 mm grid -> 2 mm grid -> ray sample) differs from once by the
  // trilinear error of the field: |f''| h^2 / 8 with |f''| <= 0.4 / 17^2 per mm^2, h = 3 mm,
  // about 0.002 per sample; composited colours differ by less than a few times that.
  double worst = 0.0, sum = 0.0;
  std::size_t covered = 0;
  const std::size_t n = own->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto & a = own->GetBufferPointer()[i];
    const auto & b = onReference->GetBufferPointer()[i];
    for (unsigned int c = 0; c < 4; ++c)
      worst = std::max(worst, static_cast<double>(std::abs(a[c] - b[c])));
    sum += std::abs(a[3] - b[3]);
    covered += a[3] > 0.01f;
  }
  EXPECT_GT(covered, n / 4); // the dependent is seen over much of the picture
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(sum / static_cast<double>(n), 0.002);
}
