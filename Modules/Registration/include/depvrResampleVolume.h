#ifndef depvrResampleVolume_h
#define depvrResampleVolume_h

#include "depvrImageTypes.h"
#include "itkMatrixOffsetTransformBase.h"
#include <ostream>
#include <string>

namespace depvr
{
/** \class InterpolationEnums
 * \brief How a volume is sampled between voxel centres when it is resampled.
 * \ingroup depvrRegistration */
class InterpolationEnums
{
public:
  /** The interpolators. */
  enum class Interpolator
  {
    /** Trilinear. */
    Linear,
    /** Cubic B-spline. */
    BSpline, // cubic B-spline
    /** Nearest neighbour (for labels and masks). */
    Nearest
  };
};
/** \brief Writes "linear", "bspline" or "nearest".
 * \ingroup depvrRegistration */
std::ostream &
operator<<(std::ostream & os, InterpolationEnums::Interpolator interpolator);
/** \brief "linear", "bspline", "nearest"; throws std::invalid_argument.
 * \ingroup depvrRegistration */
InterpolationEnums::Interpolator
InterpolatorFromString(const std::string & name);

/** \brief The moving volume sampled on the fixed volume's grid (size, spacing, origin, direction):
 * out(x) = moving(T(x)) for each fixed voxel centre x, with T the fixed point -> moving point
 * transform (identity when null); 0 outside the moving domain. Float 3D only.
 * \ingroup depvrRegistration
 * \sa RigidRegistration */
VolumeType::Pointer
ResampleVolume(const VolumeType * moving, const VolumeType * fixedGrid,
               const itk::MatrixOffsetTransformBase<double, 3, 3> * fixedToMoving,
               InterpolationEnums::Interpolator interpolator = InterpolationEnums::Interpolator::Linear);

} // namespace depvr

#endif
