// --tolerance E: the step and opacity floors for an error budget of E grey levels.
#include "depvrToleranceSettings.h"

#include "depvrClassificationTable.h"
#include "depvrEmptySpaceGrid.h"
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

namespace
{
/** The longest chord of a skipping block of `image` (kBlock cells a side), mm: 0 without an image. */
double
BlockChordMm(const VolumeType * image)
{
  if (!image)
  {
    return 0.0;
  }
  double d2 = 0.0;
  for (unsigned int a = 0; a < 3; ++a)
  {
    const double side = static_cast<double>(detail::EmptySpaceGrid::kBlock) * image->GetSpacing()[a];
    d2 += side * side;
  }
  return std::sqrt(d2);
}

/** The order of convergence that two successive differences show, within [kLowestOrder,
 * kHighestOrder] (the highest where the finer difference vanishes). */
double
ObservedOrder(double coarser, double finer)
{
  if (!(finer > 0.0))
  {
    return kHighestOrder;
  }
  if (!(coarser > 0.0))
  {
    return kLowestOrder;
  }
  return std::min(kHighestOrder, std::max(kLowestOrder, std::log2(coarser / finer)));
}
/** The error of a picture over its difference to the picture 4 times finer (the gain g_2), from
 * the same ratio measured one level coarser: `wide` the difference to the picture 8 times finer,
 * `narrow` to 4 times finer, so wide / narrow = g_2 / g_3. The tail beyond the reference shrinks
 * by r = 2^-p per halving, so g_3 - 1 = r (g_2 - 1) and g_2 = m (1 - r) / (1 - m r). Within
 * [1 / sqrt(1 - r^4), 1 / (1 - r^2)]: the tail uncorrelated with the difference (it adds in
 * quadrature) and aligned with it (the triangle inequality). Where the errors of the steps are
 * self-similar (the order-p model), this is the constant of that model measured on the view. */
double
CalibratedGain(double wide, double narrow, double r)
{
  const double lowest = 1.0 / std::sqrt(1.0 - r * r * r * r), highest = 1.0 / (1.0 - r * r);
  if (!(narrow > 0.0))
  {
    return highest;
  }
  const double m = wide / narrow;
  const double g = m * r < 1.0 ? m * (1.0 - r) / (1.0 - m * r) : highest;
  return std::min(highest, std::max(lowest, g));
}
} // namespace

ToleranceSettings
ChooseToleranceSettings(double greyLevels, DependentRenderingImageFilter * renderer, const PictureFunction & picture,
                        double longestRayMm)
{
  ToleranceSettings t = ToleranceFloors(greyLevels, longestRayMm);
  const VolumeType * dependent =
    renderer->GetMode() == DependentRenderingEnums::Mode::Reference ? nullptr : renderer->GetDependentImage();
  // Where a dependent value is transparent, a ray that meets only values under the floor would
  // turn from defined (saturated hue) to undefined (grey) in the fusion: a jump no bound on the
  // lost opacity covers. The rigorous floor then stays the model's; the measured floors below
  // may still rise, since their measurement sees such jumps.
  const bool dependentFloorAllowed =
    dependent && renderer->GetDependentTransferFunction() && VisibleEverywhere(dependent, *renderer);
  if (!dependentFloorAllowed)
  {
    t.DependentFloor = ClassificationTable::kOpacityFloorPerMm;
  }
  double h = std::min(FinestSpacing(renderer->GetReferenceImage()), FinestSpacing(dependent));
  if (!std::isfinite(h) || !(h > 0.0))
  {
    h = 1.0; // volumes of one voxel: no spacing to follow
  }
  const double coarsest = std::exp2(std::floor(std::log2(kCoarsestStepInVoxels * h)));
  const double finest = kFinestStepInVoxels * h;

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
  uint64_t samples = 0;
  auto render = [&](double s, double fr, double fd) {
    renderer->SetStep(s);
    renderer->SetReferenceOpacityFloor(fr);
    renderer->SetDependentOpacityFloor(fd);
    renderer->Update();
    samples = renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount();
    RGBImageType::Pointer p = picture(renderer->GetReferenceOutput(), renderer->GetDependentOutput());
    return p;
  };

  // 1. The floors, measured at the coarsest step against the model's floors. The candidates
  // start at the block rule (a block whose largest opacity along its longest chord d moves a
  // channel by less than the budget: 2 f d <= E / 255, 8 f d for the dependent's hue) and fall by
  // 4 down to the rigorous floors of ToleranceFloors (whose bound needs no measurement). Each is
  // measured; of those whose error is within kMeasuredFloorShareOfTolerance of E, the one that
  // leaves the fewest samples per unit of the step's remaining budget (the step's error is at
  // least first order: the samples grow as 1 / budget) is taken.
  const RGBImageType::Pointer unfloored =
    render(coarsest, ClassificationTable::kOpacityFloorPerMm, ClassificationTable::kOpacityFloorPerMm);
  const double unflooredSamples = static_cast<double>(samples);
  const double budget = greyLevels / kGreyLevels;
  const double referenceChord = std::max(BlockChordMm(renderer->GetReferenceImage()), 1e-9);
  const double dependentChord = std::max(BlockChordMm(dependent), 1e-9);
  // The reference's floor first (the dependent's rigorous), then the dependent's with it: a
  // dependent floor that breaks the fusion must not cost the reference its skipping.
  double bestCost = HUGE_VAL, chosenReference = t.ReferenceFloor, chosenDependent = t.DependentFloor;
  GreyError floorError; // of the floors chosen
  bool measured = false;
  for (int stage = 0; stage < (dependent ? 2 : 1); ++stage)
  {
    const double baseReference = chosenReference;
    for (double fraction = 1.0;; fraction /= 4.0)
    {
      const double fr =
        stage == 0 ? std::max(t.ReferenceFloor, fraction * budget / (2.0 * referenceChord)) : baseReference;
      const double fd =
        stage == 1 ? std::max(t.DependentFloor, fraction * budget / (8.0 * dependentChord)) : t.DependentFloor;
      const bool rigorous = stage == 0 ? fr <= t.ReferenceFloor : fd <= t.DependentFloor;
      const RGBImageType::Pointer p = render(coarsest, fr, fd);
      const GreyError e = PictureGreyError(p, unfloored);
      const double left = std::min(1.0 - e.Rmse / greyLevels, 1.0 - e.P99 / (2.0 * greyLevels));
      t.FloorsTried.push_back(
        { fr, fd, e.Rmse, e.P99, static_cast<double>(samples) / std::max(unflooredSamples, 1.0) });
      if (e.Rmse <= kMeasuredFloorShareOfTolerance * greyLevels &&
          e.P99 <= 2.0 * kMeasuredFloorShareOfTolerance * greyLevels && left > 0.0)
      {
        // Within a thousandth, the lower floors (tried later) win: the same speed for less risk.
        const double cost = static_cast<double>(samples) / left;
        if (cost <= bestCost * (1.0 + 1e-3))
        {
          bestCost = std::min(bestCost, cost);
          chosenReference = fr;
          chosenDependent = fd;
          floorError = e;
          measured = true;
        }
      }
      if (rigorous)
      {
        break;
      }
    }
  }
  if (measured)
  {
    t.ReferenceFloor = chosenReference;
    t.DependentFloor = chosenDependent;
  }
  else
  {
    // Not even the rigorous floors measured within the share (they are within it by their
    // bound): kept, charged their bound.
    floorError.Rmse = floorError.P99 = kFloorShareOfTolerance * greyLevels;
  }
  t.FloorRmse = floorError.Rmse;
  t.FloorP99 = floorError.P99;
  const double rmseBudget = greyLevels - floorError.Rmse;
  const double p99Budget = 2.0 * greyLevels - floorError.P99;

  // 2. The step, with those floors, on the view's preview: the pictures P_i at s_i = coarsest /
  // 2^i. The error of s_i is estimated from its difference to P_{i+2}, four times finer, times a
  // gain: the error is e(s_i) = (P_i - P_{i+2}) + e(s_i / 4), and e(s_i / 4) is r^2 of e(s_i)
  // for an error of order p (r = 2^-p, p the order that P_i - P_{i+1} and P_{i+1} - P_{i+2}
  // show, within [1, 2]). How that tail adds to the difference (in quadrature where the errors
  // of the steps are uncorrelated, as the termination sample's quantisation nearly is; in full
  // where they are proportional) is measured one and two levels coarser, where the picture 8
  // times finer is at hand (CalibratedGain); the larger gain is taken. Comparing with P_{i+1}
  // only, at a gain 1 / (1 - r), overstated the error up to twice (the first version: E = 1
  // took half the step it needed). The first s_i whose estimate is within the budget is
  // refined between 2 s_i (which was not) and s_i by quarter octaves, against the same P_{i+2}.
  // The candidates down to the finest, and two halvings below it as references only.
  std::vector<double> steps;
  std::size_t candidates = 0;
  for (double s = coarsest; s >= finest * (1.0 - 1e-9); s /= 2.0)
  {
    steps.push_back(s);
    ++candidates;
  }
  steps.push_back(steps.back() / 2.0);
  steps.push_back(steps.back() / 2.0);
  std::vector<RGBImageType::Pointer> pictures;
  auto pictureAt = [&](std::size_t i) {
    while (pictures.size() <= i)
    {
      pictures.push_back(render(steps[pictures.size()], t.ReferenceFloor, t.DependentFloor));
    }
    return pictures[i];
  };
  auto within = [&](const GreyError & e) { return e.Rmse <= rmseBudget && e.P99 <= p99Budget; };
  t.Step = steps[candidates - 1]; // the finest, if none meets the budget
  GreyError gain;                  // estimated error over |P_i - P_{i+2}|, per measure
  for (std::size_t i = 0; i < candidates; ++i)
  {
    const std::size_t reference = i + 2; // the picture the estimate compares with
    const GreyError a0 = PictureGreyError(pictureAt(i), pictureAt(i + 1));
    const GreyError a1 = PictureGreyError(pictureAt(i + 1), pictureAt(reference));
    const double order = ObservedOrder(a0.Rmse, a1.Rmse);
    const double r = std::exp2(-order);
    const GreyError d = PictureGreyError(pictureAt(i), pictureAt(reference));
    if (i > 0)
    {
      // The constant measured one level coarser, where the picture 8 times finer is at hand,
      // and two levels coarser where there is one: the larger of the two, since the errors are
      // self-similar across steps only roughly.
      gain.Rmse = gain.P99 = 0.0;
      for (std::size_t j = i - std::min<std::size_t>(i, 2); j < i; ++j)
      {
        const GreyError wide = PictureGreyError(pictureAt(j), pictureAt(j + 3));
        const GreyError narrow = PictureGreyError(pictureAt(j), pictureAt(j + 2));
        gain.Rmse = std::max(gain.Rmse, CalibratedGain(wide.Rmse, narrow.Rmse, r));
        gain.P99 = std::max(gain.P99, CalibratedGain(wide.P99, narrow.P99, r));
      }
    }
    else
    {
      gain.Rmse = gain.P99 = 1.0 / (1.0 - r * r); // the triangle inequality's bound
    }
    GreyError e;
    e.Rmse = gain.Rmse * d.Rmse;
    e.P99 = gain.P99 * d.P99;
    t.StepsTried.push_back(steps[i]);
    t.EstimatedRmse.push_back(e.Rmse);
    t.EstimatedP99.push_back(e.P99);
    if (!within(e))
    {
      continue;
    }
    t.Step = steps[i];
    if (i > 0)
    {
      for (double q : { 0.75, 0.5, 0.25 })
      {
        // Against the same P_{i+2}, k = s / s_{i+2} between 4 and 8 times finer: the tail beyond
        // it is (s_{i+2} / s)^p of the error, so the gain's excess over 1 scales by that over r^2.
        const double s = steps[i] * std::exp2(q);
        const double rho = std::pow(steps[reference] / s, order);
        const double r2 = std::exp2(-2.0 * order);
        const GreyError dc = PictureGreyError(render(s, t.ReferenceFloor, t.DependentFloor), pictureAt(reference));
        GreyError c;
        c.Rmse = (1.0 + (gain.Rmse - 1.0) * rho / r2) * dc.Rmse;
        c.P99 = (1.0 + (gain.P99 - 1.0) * rho / r2) * dc.P99;
        t.StepsTried.push_back(s);
        t.EstimatedRmse.push_back(c.Rmse);
        t.EstimatedP99.push_back(c.P99);
        if (within(c))
        {
          t.Step = s;
          break;
        }
      }
    }
    break;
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
