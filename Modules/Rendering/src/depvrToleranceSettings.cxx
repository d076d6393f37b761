// --tolerance E: the step and opacity floors for an error budget of E grey levels.
#include "depvrToleranceSettings.h"

#include "depvrClassificationTable.h"
#include "depvrDependentRenderingImageFilter.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
/** The step, in voxels of the finer volume, for E grey levels: measured fused-picture RMSE
 * against the ground truth grows about as step^1.5 (trilinear reconstruction, the wall's
 * position quantised to a step); the factor keeps a margin of 2 on the calibration data. */
double
StepInVoxels(double greyLevels)
{
  const double s = kStepAtOneGreyLevel * std::pow(greyLevels, kStepExponent);
  return std::min(kMaximumStepInVoxels, std::max(kMinimumStepInVoxels, s));
}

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
ChooseToleranceSettings(double greyLevels, const VolumeType * reference, const VolumeType * dependent,
                        double longestRayMm)
{
  ToleranceSettings t;
  double h = std::min(FinestSpacing(reference), FinestSpacing(dependent));
  if (!std::isfinite(h) || !(h > 0.0))
  {
    h = 1.0; // volumes of one voxel: no spacing to follow
  }
  t.Step = StepInVoxels(greyLevels) * h;
  // 2 f L <= budget (reference); 4 x 2 f L <= budget (dependent, through the hue).
  const double budget = kFloorShareOfTolerance * greyLevels / kGreyLevels;
  const double length = std::max(longestRayMm, 1e-9);
  t.ReferenceFloor = std::max(ClassificationTable::kOpacityFloorPerMm, budget / (2.0 * length));
  t.DependentFloor = std::max(ClassificationTable::kOpacityFloorPerMm, budget / (8.0 * length));
  return t;
}

} // namespace depvr
