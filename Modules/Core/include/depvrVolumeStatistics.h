#ifndef depvrVolumeStatistics_h
#define depvrVolumeStatistics_h

#include "depvrImageTypes.h"
#include <array>
#include <vector>

namespace depvr
{
/** Finite minimum and maximum of a volume (NaN and +-Inf voxels ignored); both NaN when no
 * voxel is finite. */
void
FiniteRange(const VolumeType * image, double & minimum, double & maximum);

/** Percentiles (q in [0,100]) of the finite non-zero voxels, from a deterministic subsample of
 * at most 2^18 voxels: the robust statistics behind the default transfer functions (zero is
 * the background of brain-extracted MRI, PET and the phantoms). Falls back to all finite voxels
 * when none is non-zero; returns zeros for a volume without finite voxels. */
std::vector<double>
NonZeroPercentiles(const VolumeType * image, const std::vector<double> & q);

/** Gradient magnitude (value units per mm) below which shading treats a gradient as zero:
 * 1e-6 of the volume's value range per smallest voxel spacing, the range being P1..P99 of the
 * non-zero voxels (one outlier voxel must not flatten the picture), or the finite range when
 * those coincide. Relative, so that a volume in other units (1e-12 m^2/s instead of mm^2/s) is
 * shaded alike; above the float rounding of interpolated differences (about 1e-7 of them), so
 * rounding in a flat region gives no normal. 0 for a constant volume. */
double
FlatGradientThreshold(const VolumeType * image);

/** The value range [low, high] of a default ramp (opacity, grey, window) between two
 * percentiles. When they coincide at a non-zero value v (a mask, a label map, a constant
 * volume), the range ends at v, so that v gets the ramp's high end. For v > 0 it starts at 0
 * (the background the non-zero percentiles leave out) or at the finite minimum if that lies
 * between 0 and v; for v < 0 at the minimum below v; else `width` below v. Both 0 (no non-zero
 * voxel): [0, width], where nothing stands out. */
std::array<double, 2>
DefaultRampRange(const VolumeType * image, double low, double high, double width);

} // namespace depvr

#endif
