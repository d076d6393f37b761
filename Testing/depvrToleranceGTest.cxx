// --tolerance E (ChooseToleranceSettings): the fused picture within E grey levels of the ground
// truth (RMSE <= E, 99th-percentile pixel error <= 2 E), and no more samples than the fastest
// fixed halving step that meets the same bound, on volumes the rule was not designed on (it was
// designed on the real pair: ch2bet and the simulated PET): the pots phantom with a sigmoid
// everywhere above 0, a noisy synthetic pair on two grids through a rigid transform, and a ball
// in a faint haze. The expectation is GroundTruthRenderer's picture (double precision, no table,
// no skipping, no floor) at a step fine enough that halving it changes the picture by less than
// a tenth of the smallest budget.
#include "depvrDependentRenderingImageFilter.h"
#include "depvrGroundTruthRenderer.h"
#include "depvrHSVFusionImageFilter.h"
#include "depvrPotsPhantom.h"
#include "depvrSigmoidTransferFunction.h"
#include "depvrTestVolumes.h"
#include "depvrToleranceSettings.h"
#include "itkEuler3DTransform.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

using namespace depvr;
using namespace depvr::testing;

namespace
{
struct GreyError
{
  double Rmse = 0.0;
  double P99 = 0.0;
};

/** RMSE over channels, and the 99th percentile over pixels of the largest channel error, in grey
 * levels of the 8-bit picture (x 255, before rounding). */
GreyError
Compare(const RGBImageType * a, const RGBImageType * b)
{
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  std::vector<double> worst(n, 0.0);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
    {
      const double d = 255.0 * std::abs(static_cast<double>(a->GetBufferPointer()[i][k]) - b->GetBufferPointer()[i][k]);
      sum += d * d;
      worst[i] = std::max(worst[i], d);
    }
  std::sort(worst.begin(), worst.end());
  return { std::sqrt(sum / (3.0 * n)), worst[static_cast<std::size_t>(std::ceil(0.99 * n)) - 1] };
}

RGBImageType::Pointer
Fuse(const RGBAImageType * reference, const RGBAImageType * dependent)
{
  auto fusion = HSVFusionImageFilter::New();
  fusion->SetReferenceImage(reference);
  fusion->SetDependentImage(dependent);
  fusion->Update();
  RGBImageType::Pointer picture = fusion->GetOutput();
  picture->DisconnectPipeline();
  return picture;
}

RGBAImageType::Pointer
ImageOf(const std::vector<GroundTruthRenderer::Pixel> & pixels, const RGBAImageType * like, bool dependent)
{
  auto image = RGBAImageType::New();
  image->CopyInformation(like);
  image->SetRegions(like->GetLargestPossibleRegion());
  image->Allocate();
  for (std::size_t i = 0; i < pixels.size(); ++i)
    for (int k = 0; k < 4; ++k)
      image->GetBufferPointer()[i][k] =
        static_cast<float>(dependent ? pixels[i].Dependent[k] : pixels[i].Reference[k]);
  return image;
}

/** The scene every check of one pair renders: shaded, fused, from an oblique view. */
struct Scene
{
  const VolumeType * Reference;
  const VolumeType * Dependent;
  TransferFunction * ReferenceFunction;
  TransferFunction * DependentFunction;
  const GroundTruthRenderer::TransformType * Transform = nullptr;
  unsigned int Size = 56;
};

DependentRenderingImageFilter::Pointer
MakeRenderer(const Scene & s)
{
  auto f = MakeFilter(s.Reference, s.Dependent, s.ReferenceFunction, s.DependentFunction, CameraEnums::View::Left,
                      s.Size, s.Size, 0.5);
  f->GetCamera()->SetAzimuth(-35.0);
  f->GetCamera()->SetElevation(20.0);
  f->SetShading(true);
  if (s.Transform)
    f->SetTransform(s.Transform);
  f->UpdateOutputInformation();
  return f;
}

RGBImageType::Pointer
Truth(const Scene & s, DependentRenderingImageFilter * like, double step)
{
  GroundTruthRenderer::Settings settings;
  settings.Step = step;
  settings.Threshold = like->GetThreshold();
  settings.Shading = true;
  settings.Phong = like->GetPhong();
  GroundTruthRenderer truth(s.Reference, s.Dependent, s.ReferenceFunction, s.DependentFunction,
                            like->GetCameraFrame(), settings, s.Transform);
  const auto pixels = truth.RenderAll();
  return Fuse(ImageOf(pixels, like->GetReferenceOutput(), false), ImageOf(pixels, like->GetReferenceOutput(), true));
}

/** Every E in `tolerances` meets its bound; returns the samples each E took. */
std::vector<uint64_t>
ExpectBoundsHold(const Scene & s, const std::vector<double> & tolerances, double truthStep)
{
  auto renderer = MakeRenderer(s);
  renderer->Update(); // outputs allocated for the truth's images
  const auto coarse = Truth(s, renderer, 2.0 * truthStep);
  const auto truth = Truth(s, renderer, truthStep);
  // The truth is converged well below the smallest budget: its own error is about its change on
  // halving (first order), at most a fifth of that budget.
  EXPECT_LT(Compare(coarse, truth).Rmse, 0.2 * tolerances.front());
  // The fixed steps (halvings from 2 mm, the model's floors) and their measured errors: the
  // fastest that meets a bound is the one --tolerance must not be slower than.
  struct Fixed
  {
    double Step;
    GreyError Error;
    uint64_t Samples;
  };
  std::vector<Fixed> fixed;
  for (double step = 2.0; step >= truthStep * 2.0 * (1.0 - 1e-9); step /= 2.0)
  {
    renderer->SetStep(step);
    renderer->Update();
    fixed.push_back({ step, Compare(Fuse(renderer->GetReferenceOutput(), renderer->GetDependentOutput()), truth),
                      renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount() });
  }
  std::vector<uint64_t> samples;
  for (double e : tolerances)
  {
    const ToleranceSettings t = ChooseToleranceSettings(e, renderer, Fuse, LongestRayMm(s.Reference));
    const Fixed * fastest = nullptr; // the coarsest fixed step that meets the same bound
    for (const auto & f : fixed)
      if (!fastest && f.Error.Rmse <= e && f.Error.P99 <= 2.0 * e)
        fastest = &f;
    renderer->SetStep(t.Step);
    renderer->SetReferenceOpacityFloor(t.ReferenceFloor);
    renderer->SetDependentOpacityFloor(t.DependentFloor);
    renderer->Update();
    const GreyError error = Compare(Fuse(renderer->GetReferenceOutput(), renderer->GetDependentOutput()), truth);
    EXPECT_LE(error.Rmse, e) << "E " << e << " step " << t.Step;
    EXPECT_LE(error.P99, 2.0 * e) << "E " << e << " step " << t.Step;
    samples.push_back(renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount());
    // At least as fast (in samples, the renderer's work) as the fastest fixed step that meets
    // the same bound, where one of those tried (down to twice the truth's step) does.
    if (fastest)
      EXPECT_LE(samples.back(), fastest->Samples) << "E " << e << " step " << t.Step << ", fixed " << fastest->Step;
  }
  return samples;
}
} // namespace

// The pots phantom (4 mm voxels), its dependent under a sigmoid that is nowhere 0.
TEST(Tolerance, BoundHoldsOnThePotsPhantom)
{
  auto phantom = PotsPhantom::New();
  phantom->SetSize(32);
  phantom->SetTolerance(1e-3);
  phantom->Generate();
  auto rtf = Ramp(0.2, 0.0, 1.0, 0.25, 0.3, 1.0);
  auto dtf = SigmoidTransferFunction::New();
  dtf->SetOffset(0.6);
  dtf->SetSlope(12.0);
  dtf->SetMaximumOpacity(0.3);
  const Scene s{ phantom->GetReference(), phantom->GetDependent(), rtf, dtf };
  const auto samples = ExpectBoundsHold(s, { 0.5, 1.0, 2.0, 4.0 }, 1.0 / 32.0);
  EXPECT_GT(samples.front(), samples.back()); // a larger budget takes fewer samples
}

// A noisy ball in a noisy background (1.2 mm voxels) and a noisy, coarser dependent (2.5 mm,
// turned) through a rigid transform: the dependent sampled on its own grid.
TEST(Tolerance, BoundHoldsOnANoisyPairOnTwoGrids)
{
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 1.0f);
  auto ref = MakeVolume({ 48, 44, 40 }, { 1.2, 1.2, 1.2 }, [&](const VolumeType::PointType & p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + 1.3 * p[2] * p[2]);
    return static_cast<float>(1.0 / (1.0 + std::exp((r - 17.0) / 1.5)) + 0.04 * noise(rng));
  });
  VolumeType::DirectionType turned;
  turned.SetIdentity();
  turned[0][0] = std::cos(0.3), turned[0][1] = -std::sin(0.3), turned[1][0] = std::sin(0.3),
  turned[1][1] = std::cos(0.3);
  auto dep = MakeVolume(
    { 26, 24, 22 }, { 2.5, 2.5, 2.5 },
    [&](const VolumeType::PointType & p) {
      const double d = std::hypot(p[0] - 6.0, p[1] + 4.0, p[2] - 3.0);
      return static_cast<float>(10.0 * std::exp(-d * d / 60.0) + 0.3 * noise(rng));
    },
    &turned);
  auto transform = itk::Euler3DTransform<double>::New();
  transform->SetRotation(0.04, -0.06, 0.09);
  itk::Euler3DTransform<double>::OutputVectorType t;
  t[0] = 1.0, t[1] = -1.5, t[2] = 0.5;
  transform->SetTranslation(t);
  auto rtf = Ramp(0.3, 0.0, 0.9, 0.4, 0.3, 1.0);
  auto dtf = SigmoidTransferFunction::New();
  dtf->SetOffset(5.0);
  dtf->SetSlope(2.0);
  dtf->SetMaximumOpacity(0.7);
  dtf->SetColorPoints({ { 2.0, { { 0.0, 0.0, 0.0 } } }, { 6.5, { { 1.0, 1.0, 1.0 } } } });
  // 160 pixels a side: the step is chosen on a 128-pixel preview, another picture than the one
  // that is measured.
  Scene s{ ref, dep, rtf, dtf, transform, 160 };
  ExpectBoundsHold(s, { 1.0, 2.0, 4.0 }, 1.0 / 64.0);
}

// The floors are below what a ray can show: a fiftieth of the budget of E grey levels over the
// longest ray (2 f L for the reference, 8 f L for the dependent's hue).
TEST(Tolerance, FloorsSpendAFiftiethOfTheBudgetOverTheLongestRay)
{
  auto v = MakeVolume({ 11, 11, 11 }, { 1.0, 2.0, 0.5 }, [](const VolumeType::PointType &) { return 0.0f; });
  const double longest = LongestRayMm(v);
  EXPECT_NEAR(longest, std::sqrt(10.0 * 10.0 + 20.0 * 20.0 + 5.0 * 5.0), 1e-9);
  for (double e : { 0.25, 1.0, 4.0 })
  {
    const ToleranceSettings t = ToleranceFloors(e, longest);
    EXPECT_NEAR(2.0 * t.ReferenceFloor * longest * 255.0, 0.02 * e, 1e-9);
    EXPECT_NEAR(8.0 * t.DependentFloor * longest * 255.0, 0.02 * e, 1e-9);
  }
}

// A faint tail everywhere (a reference ramp that starts at 2e-5 per mm of white haze, a sigmoid
// over the dependent): where E allows, the floors rise to the block rule (a block whose largest
// opacity along its longest chord moves a channel by less than the budget) and skipping leaps
// over the haze, while the bound holds and the step is no finer than the fastest fixed step that
// meets it.
TEST(Tolerance, FaintTailsAreSkippedWhereTheBudgetAllows)
{
  auto ref = MakeVolume({ 40, 40, 40 }, { 1.5, 1.5, 1.5 }, [](const VolumeType::PointType & p) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return static_cast<float>(1.0 / (1.0 + std::exp((r - 18.0) / 1.5)));
  });
  auto dep = MakeVolume({ 40, 40, 40 }, { 1.5, 1.5, 1.5 }, [](const VolumeType::PointType & p) {
    const double d2 = (p[0] - 5.0) * (p[0] - 5.0) + p[1] * p[1] + (p[2] + 4.0) * (p[2] + 4.0);
    return static_cast<float>(2.5 + 7.5 * std::exp(-d2 / 80.0));
  });
  auto rtf = Ramp(0.0, 2e-5, 1.0, 0.5, 1.0, 1.0);
  auto dtf = SigmoidTransferFunction::New();
  dtf->SetOffset(6.0);
  dtf->SetSlope(1.5);
  dtf->SetMaximumOpacity(0.4);
  const Scene s{ ref, dep, rtf, dtf };
  ExpectBoundsHold(s, { 1.0, 4.0 }, 1.0 / 32.0);

  auto renderer = MakeRenderer(s);
  const double longest = LongestRayMm(ref);
  const ToleranceSettings t = ChooseToleranceSettings(4.0, renderer, Fuse, longest);
  const ToleranceSettings rigorous = ToleranceFloors(4.0, longest);
  // The haze (2e-5 per mm) lies under the floor chosen, far above the rigorous one.
  EXPECT_GT(t.ReferenceFloor, 2e-5);
  EXPECT_LT(rigorous.ReferenceFloor, 2e-5);
  auto samplesWith = [&](double referenceFloor, double dependentFloor) {
    renderer->SetStep(t.Step);
    renderer->SetReferenceOpacityFloor(referenceFloor);
    renderer->SetDependentOpacityFloor(dependentFloor);
    renderer->Update();
    return static_cast<double>(renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount());
  };
  const double chosen = samplesWith(t.ReferenceFloor, t.DependentFloor);
  const double fine = samplesWith(rigorous.ReferenceFloor, rigorous.DependentFloor);
  // The ball fills about a sixth of the box: most samples of the haze are skipped.
  EXPECT_LT(chosen, 0.6 * fine) << chosen << " against " << fine;
}
