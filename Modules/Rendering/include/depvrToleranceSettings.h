#ifndef depvrToleranceSettings_h
#define depvrToleranceSettings_h

#include "depvrImageTypes.h"

namespace depvr
{
/** The step and opacity floors that `--tolerance E` chooses (grey levels of the 8-bit picture).
 * \sa ChooseToleranceSettings, DependentRenderingImageFilter */
struct ToleranceSettings
{
  double Step = 0.5;            // mm
  double ReferenceFloor = 0.0;  // opacity per mm below which the reference is transparent
  double DependentFloor = 0.0;  // the same for the dependent
};

/** Grey levels of the 8-bit picture per unit of a [0, 1] colour channel. */
constexpr double kGreyLevels = 255.0;
/** The share of the error budget E left to the opacity floors (the step takes the rest). */
constexpr double kFloorShareOfTolerance = 0.25;
/** Bounds of --tolerance, grey levels. */
constexpr double kMaximumTolerance = 255.0;
/** The step rule (ChooseToleranceSettings): kStepAtOneGreyLevel x E^kStepExponent voxels of the
 * finer volume, within [kMinimumStepInVoxels, kMaximumStepInVoxels]. */
constexpr double kStepAtOneGreyLevel = 0.35;
constexpr double kStepExponent = 0.6;
constexpr double kMinimumStepInVoxels = 1.0 / 32.0;
constexpr double kMaximumStepInVoxels = 2.0;

/** Settings whose picture is within `greyLevels` E of GroundTruthRenderer's (the same model,
 * early termination at the same threshold, converged step): RMSE <= E and 99th-percentile pixel
 * error <= 2 E, as measured (docs/accuracy.md, `bench --accuracy`).
 *
 * The step is a multiple of the finer voxel spacing of the two volumes, from the error that
 * trilinear reconstruction and the termination's discretisation leave at each step (calibrated
 * on the real pair, checked on other volumes by the tests). The floors take a quarter of the
 * budget by a bound that holds for any data: below a floor f per mm, a ray of at most
 * `longestRayMm` L loses at most f L of opacity, which changes a channel of the picture by at
 * most 2 f L (the lost light and the light it hid); the dependent's grey level becomes hue, up
 * to 4 times steeper in HSV fusion. So a block whose largest opacity is below its floor is
 * skipped, since its contribution along any chord, and along the whole ray, is within the
 * budget. */
ToleranceSettings
ChooseToleranceSettings(double greyLevels, const VolumeType * reference, const VolumeType * dependent,
                        double longestRayMm);

/** The longest ray through the reference's domain: the diagonal of its box of voxel centres, mm. */
double
LongestRayMm(const VolumeType * reference);

} // namespace depvr

#endif
