#ifndef depvrVolumeStatistics_h
#define depvrVolumeStatistics_h

#include "depvrImageTypes.h"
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

} // namespace depvr

#endif
