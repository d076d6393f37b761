// --tolerance E: the step and opacity floors for an error budget of E grey levels.
#include "depvrToleranceSettings.h"

#include "depvrClassificationTable.h"
#include "depvrVolumeStatistics.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
double
FinestSpacing(const VolumeType * image)
{
  double h = HUGE_VAL;
  if (image)
  {
    const auto size = image->GetLargestPossibleRegion().GetSize();
    for (unsigned int a = 0; a < 3; ++a)
    {
      if (size[a] > 1) // an axis of one voxel has no spacing that matters
      {
        h = std::min(h, image->GetSpacing()[a]);
      }
    }
  }
  return h;
}

/** Whether every finite value of the dependent has an opacity above the model's floor. */
bool
VisibleEverywhere(const VolumeType * dependent, const DependentRenderingImageFilter & renderer)
{
  double lo, hi; // NaN without finite values: IsPositiveOver is then false
  FiniteRange(dependent, lo, hi);
  ClassificationTable table;
  table.Build(*renderer.GetDependentTransferFunction(), renderer.GetPhong(), renderer.GetStep());
  return table.IsPositiveOver(lo, hi);
}
} // namespace

double
LongestRayMm(const VolumeType * reference)
{
  const auto corners = DependentRenderingImageFilter::DomainCorners(reference);
  double diagonal = 0.0;
  for (const auto & a : corners)
    for (const auto & b : corners)
      diagonal = std::max(diagonal, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
  return diagonal;
}

ToleranceSettings
ToleranceFloors(double greyLevels, double longestRayMm)
{
  ToleranceSettings t;
  // 2 f L <= budget (reference); 4 x 2 f L <= budget (dependent, through the hue).
  const double budget = kFloorShareOfTolerance * greyLevels / kGreyLevels;
  const double length = std::max(longestRayMm, 1e-9);
  t.ReferenceFloor = std::max(ClassificationTable::kOpacityFloorPerMm, budget / (2.0 * length));
  t.DependentFloor = std::max(ClassificationTable::kOpacityFloorPerMm, budget / (8.0 * length));
  return t;
}

ToleranceSettings
ChooseToleranceSettings(double greyLevels, DependentRenderingImageFilter * renderer, const PictureFunction & picture,
                        double longestRayMm)
{
  ToleranceSettings t = ToleranceFloors(greyLevels, longestRayMm);
  const VolumeType * dependent =
    renderer->GetMode() == DependentRenderingEnums::Mode::Reference ? nullptr : renderer->GetDependentImage();
  if (dependent && renderer->GetDependentTransferFunction() && !VisibleEverywhere(dependent, *renderer))
  {
    // Where a dependent value is transparent, a ray that meets only values under the floor would
    // turn from defined (saturated hue) to undefined (grey) in the fusion: a jump no budget
    // covers. The floor then stays the model's.
    t.DependentFloor = ClassificationTable::kOpacityFloorPerMm;
  }
  double h = std::min(FinestSpacing(renderer->GetReferenceImage()), FinestSpacing(dependent));
  if (!std::isfinite(h) || !(h > 0.0))
  {
    h = 1.0; // volumes of one voxel: no spacing to follow
  }
  const double coarsest = std::exp2(std::floor(std::log2(kCoarsestStepInVoxels * h)));
  const double finest = kFinestStepInVoxels * h;
  const double stepShare = (1.0 - kFloorShareOfTolerance) * greyLevels;

  // The renderer's state, put back at the end.
  const auto size = renderer->GetSize();
  const double step = renderer->GetStep();
  const double referenceFloor = renderer->GetReferenceOpacityFloor();
  const double dependentFloor = renderer->GetDependentOpacityFloor();
  DependentRenderingImageFilter::SizeType preview;
  for (int a = 0; a < 2; ++a)
  {
    preview[a] = std::min<itk::SizeValueType>(size[a], kTolerancePreviewPixels);
  }
  renderer->SetSize(preview);
  renderer->SetReferenceOpacityFloor(t.ReferenceFloor);
  renderer->SetDependentOpacityFloor(t.DependentFloor);
  auto render = [&](double s) {
    renderer->SetStep(s);
    renderer->Update();
    RGBImageType::Pointer p = picture(renderer->GetReferenceOutput(), renderer->GetDependentOutput());
    return p;
  };
  double s = coarsest;
  RGBImageType::Pointer coarse = render(s);
  t.Step = s;
  double previousRmse = 0.0;
  while (s / 2.0 >= finest)
  {
    RGBImageType::Pointer fine = render(s / 2.0);
    const GreyError difference = PictureGreyError(coarse, fine);
    const double rmse = difference.Rmse, p99 = difference.P99;
    // The error at s is the difference to s / 2 over 1 - 2^-p, for the order p that the last two
    // differences show (at least 1, at most 2; 1 before there are two).
    double order = 1.0;
    if (previousRmse > 0.0 && rmse > 0.0)
    {
      order = std::min(kHighestOrder, std::max(kLowestOrder, std::log2(previousRmse / rmse)));
    }
    const double factor = 1.0 / (1.0 - std::exp2(-order));
    t.StepsTried.push_back(s);
    t.EstimatedRmse.push_back(factor * rmse);
    t.EstimatedP99.push_back(factor * p99);
    t.Step = s;
    if (factor * rmse <= stepShare && factor * p99 <= 2.0 * stepShare)
    {
      break;
    }
    s /= 2.0;
    t.Step = s; // the finest reached, if none meets the budget
    coarse = fine;
    previousRmse = rmse;
  }
  renderer->SetSize(size);
  renderer->SetStep(step);
  renderer->SetReferenceOpacityFloor(referenceFloor);
  renderer->SetDependentOpacityFloor(dependentFloor);
  return t;
}

GreyError
PictureGreyError(const RGBImageType * a, const RGBImageType * b)
{
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  std::vector<double> worst(n, 0.0);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double d = kGreyLevels * std::abs(static_cast<double>(a->GetBufferPointer()[i][k]) -
                                              static_cast<double>(b->GetBufferPointer()[i][k]));
      sum += d * d;
      worst[i] = std::max(worst[i], d);
    }
  }
  GreyError e;
  if (n == 0)
  {
    return e;
  }
  e.Rmse = std::sqrt(sum / (3.0 * static_cast<double>(n)));
  e.Max = *std::max_element(worst.begin(), worst.end());
  const std::size_t at = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1;
  std::nth_element(worst.begin(), worst.begin() + static_cast<long>(at), worst.end());
  e.P99 = worst[at];
  return e;
}

} // namespace depvr
