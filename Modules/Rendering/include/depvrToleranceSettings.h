#ifndef depvrToleranceSettings_h
#define depvrToleranceSettings_h

#include "depvrDependentRenderingImageFilter.h"
#include "depvrImageTypes.h"
#include <functional>
#include <vector>

namespace depvr
{
/** \brief The step and opacity floors that `--tolerance E` chooses (grey levels of the 8-bit picture).
 * \ingroup depvrRendering
 * \sa ChooseToleranceSettings, DependentRenderingImageFilter */
struct ToleranceSettings
{
  /** The step, mm (default 0.5). */
  double Step = 0.5;           // mm
  /** Opacity per mm below which the reference is transparent (default 0). */
  double ReferenceFloor = 0.0; // opacity per mm below which the reference is transparent
  /** Opacity per mm below which the dependent is transparent (default 0). */
  double DependentFloor = 0.0; // the same for the dependent
  // How the step was found: the steps tried (coarse to fine) and the estimated error of each.
  /** \var ToleranceSettings::EstimatedRmse
   * The estimated RMS error of each step tried, grey levels. */
  /** \var ToleranceSettings::EstimatedP99
   * The estimated 99th percentile of the error of each step tried, grey levels. */
  /** The steps tried, coarse to fine, mm. */
  std::vector<double> StepsTried, EstimatedRmse, EstimatedP99;
  /** \brief One pair of floors tried: the floors, the measured error of the preview at the
   * coarsest step against the model's floors (grey levels), and its samples as a share of the
   * model's. */
  struct FloorTrial
  {
    /** Reference floor, per mm. */
    double Reference = 0.0;
    /** Dependent floor, per mm. */
    double Dependent = 0.0;
    /** Measured RMS error, grey levels. */
    double Rmse = 0.0;
    /** Measured 99th percentile, grey levels. */
    double P99 = 0.0;
    /** Samples against the model's floors (1: nothing skipped). */
    double SampleShare = 1.0;
  };
  /** The floors tried, highest first. */
  std::vector<FloorTrial> FloorsTried;
  /** The measured error of the floors chosen, RMSE and 99th percentile, grey levels: the step
   * has the rest of the budget. */
  double FloorRmse = 0.0;
  /** \copydoc FloorRmse */
  double FloorP99 = 0.0;
};

/** Grey levels of the 8-bit picture per unit of a [0, 1] colour channel. */
constexpr double kGreyLevels = 255.0;
/** The share of the error budget E of the rigorous opacity floors (ToleranceFloors). */
constexpr double kFloorShareOfTolerance = 0.02;
/** The largest share of E that the measured floors may take (the step takes the rest). */
constexpr double kMeasuredFloorShareOfTolerance = 0.25;
/** Largest --tolerance, grey levels. */
constexpr double kMaximumTolerance = 255.0;
/** The coarsest step tried, in voxels of the finer volume (rounded down to a power of two mm). */
constexpr double kCoarsestStepInVoxels = 2.0;
/** The finest step chosen, in voxels of the finer volume (1/128); the search renders two halvings
 * below it as references for the estimate. */
constexpr double kFinestStepInVoxels = 1.0 / 128.0;
/** The orders of convergence the error estimate assumes at least and at most. */
constexpr double kLowestOrder = 1.0;
/** The highest order of convergence the error estimate assumes (2). */
constexpr double kHighestOrder = 2.0;
/** The preview the step is chosen on: the picture, at most this many pixels along each side. */
constexpr unsigned int kTolerancePreviewPixels = 128;

/** The fused (or single) picture of the renderer's two intermediate images. */
using PictureFunction = std::function<RGBImageType::Pointer(const RGBAImageType *, const RGBAImageType *)>;

/** The floors for an error budget of `greyLevels` E: a fiftieth of it, by a bound that holds for any
 * data. Below a floor f per mm, a ray of at most `longestRayMm` L loses at most f L of opacity,
 * which changes a channel of the picture by at most 2 f L (the lost light and the light it hid);
 * the dependent's grey level becomes hue, up to 4 times steeper in HSV fusion. So a block whose
 * largest opacity is below its floor is skipped: its contribution along any chord, and that of
 * all such blocks along the whole ray, stays within the floors' budget. */
ToleranceSettings
ToleranceFloors(double greyLevels, double longestRayMm);

/** Settings whose picture is within E grey levels of GroundTruthRenderer's (the same model:
 * early termination at the same threshold, a converged step): RMSE <= E and 99th-percentile
 * pixel error <= 2 E (pixel error: its largest channel difference x 255, before rounding).
 *
 * Everything is measured on the view's preview (at most kTolerancePreviewPixels a side):
 * - The floors: from the block rule (a block whose largest opacity f along its longest chord d
 *   moves a channel by less than E: 2 f d <= E / 255, 8 f d for the dependent's hue) down by
 *   factors of 4 to ToleranceFloors' rigorous floors (the reference's ladder, then the
 *   dependent's with the reference's choice), each measured at the coarsest step against
 *   the model's floors; of those within kMeasuredFloorShareOfTolerance of E, the one with the
 *   fewest samples per unit of budget left to the step. The rigorous dependent floor is the
 *   model's unless every one of its values is visible (else a ray meeting only values under the
 *   floor would turn from defined to undefined in the fusion, which no bound covers; the
 *   measured candidates see it).
 * - The step: halvings from kCoarsestStepInVoxels voxels of the finer volume (rounded down to a
 *   power of two mm) to kFinestStepInVoxels; the error of s is its difference to the picture at
 *   s / 4 times a gain that the coarser levels measure (the error model's constant, see the
 *   source); the first s within the budget left by the floors' measured error is refined by
 *   quarter octaves towards 2 s. The renderer is left as it was.
 * \sa ToleranceFloors, LongestRayMm */
ToleranceSettings
ChooseToleranceSettings(double greyLevels, DependentRenderingImageFilter * renderer, const PictureFunction & picture,
                        double longestRayMm);

/** The longest ray through the reference's domain: the diagonal of its box of voxel centres, mm. */
double
LongestRayMm(const VolumeType * reference);

/** \brief A picture's error against another, in grey levels of the 8-bit output (the [0, 1]
 * values x 255, before rounding). \ingroup depvrRendering */
struct GreyError
{
  /** Root mean square difference over every channel of every pixel. */
  double Rmse = 0.0;
  /** 99th percentile over pixels of the largest channel difference. */
  double P99 = 0.0;
  /** Largest channel difference. */
  double Max = 0.0;
};

/** The GreyError of picture a against picture b (same size); all 0 for empty pictures. Used by
 * ChooseToleranceSettings and by `depvr bench --accuracy`. */
GreyError
PictureGreyError(const RGBImageType * a, const RGBImageType * b);

} // namespace depvr

#endif
