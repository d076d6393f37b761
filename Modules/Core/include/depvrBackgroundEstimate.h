#ifndef depvrBackgroundEstimate_h
#define depvrBackgroundEstimate_h

#include "depvrImageTypes.h"
#include <cstddef>
#include <vector>

namespace depvr
{
/** \brief Multiples of the background noise above the background level at which default transfer
 * functions start: a Gaussian background exceeds it in 3e-7 of its voxels (5).
 * \ingroup depvrCore */
constexpr double kBackgroundNoiseMultiple = 5.0;

/** \class BackgroundEstimate
 * \brief The background of a volume and its noise, from the histogram of its finite voxels
 * (EstimateBackground): what a scanner's image holds outside the object.
 *
 * Level: the mode of the lower half of the values (the background outnumbers any one tissue
 * value there): a 64-bin histogram's fullest bin, refined four times to the median of the voxels
 * within one Noise of it. Noise: 1.4826 times the median distance below Level of the voxels below it (the
 * lower side of the background peak, where no tissue adds to it; 1.4826 makes it the standard
 * deviation of Gaussian noise). Threshold: Level + kBackgroundNoiseMultiple * Noise. Noisy: the
 * background has noise (above a thousandth of P1..P99: less is the rounding of a blurred image's
 * tails), takes many values (fewer than half the voxels within one Noise of Level equal it: not a
 * piecewise-constant volume) and is one: at least kMinimumBackgroundFraction of the voxels
 * lie within 3 Noise of Level, and Level lies in the bottom quarter of the values' P1..P99 (of
 * P1..P99.99 when 90% of the voxels lie within 3 Noise of Level: an object in under 1% of the voxels). A brain-extracted MRI, our phantoms and a PET that is exactly 0
 * outside the head are not noisy; a reconstructed PET or a whole-head MRI is.
 * \ingroup depvrCore
 * \sa EstimateBackground, ForegroundPercentiles, NonZeroPercentiles
 */
struct BackgroundEstimate
{
  /** The least fraction of the finite voxels within 3 Noise of Level for a noisy background (0.1). */
  static constexpr double kMinimumBackgroundFraction = 0.1;
  /** The background level, in the volume's units (grey levels). */
  double Level = 0.0;
  /** The background noise (a standard deviation), in the volume's units. */
  double Noise = 0.0;
  /** Level + kBackgroundNoiseMultiple * Noise, in the volume's units. */
  double Threshold = 0.0;
  /** The fraction (0 to 1) of the finite voxels within 3 Noise of Level. */
  double Fraction = 0.0; // of the finite voxels within 3 Noise of Level
  /** Whether the volume has a noisy background (see the class description). */
  bool Noisy = false;
};

/** \brief The background of the volume's finite voxels, from the same deterministic subsample of at
 * most 2^18 voxels as NonZeroPercentiles. All 0 for a volume without finite voxels.
 * \ingroup depvrCore */
BackgroundEstimate
EstimateBackground(const VolumeType * image);

/** \brief The percentiles behind the default transfer functions: of the finite voxels above the
 * background threshold when the background is noisy, else NonZeroPercentiles (zero being the
 * background of brain-extracted MRI, of PET that is 0 outside the head, of the phantoms). `q` holds the percentiles (0 to 100); the result holds one value per entry of q.
 * \ingroup depvrCore */
std::vector<double>
ForegroundPercentiles(const VolumeType * image, const BackgroundEstimate & background, const std::vector<double> & q);

} // namespace depvr

#endif
