#ifndef depvrTargetRegistrationError_h
#define depvrTargetRegistrationError_h

#include "depvrImageTypes.h"
#include "itkTransform.h"

namespace depvr
{
/** \brief Distances |A(x) - B(x)| in mm between two transforms of the same points x.
 * \ingroup depvrRegistration
 * \sa ComputeTargetRegistrationError */
struct TargetRegistrationError
{
  /** Mean distance, in mm. */
  double Mean{ 0.0 };
  /** Largest distance, in mm. */
  double Maximum{ 0.0 };
  /** Number of points x measured. */
  std::size_t Points{ 0 };
};

/** \brief Target registration error of an estimated transform against the true one, over the voxel
 * centres x of mask where mask(x) > 0 (every stride-th voxel along each axis): the points of the
 * brain when mask is a brain-extracted MRI. Both transforms map fixed points to moving points.
 * \ingroup depvrRegistration
 * \sa RigidRegistration */
TargetRegistrationError
ComputeTargetRegistrationError(const itk::Transform<double, 3, 3> * estimated, const itk::Transform<double, 3, 3> * truth,
                               const VolumeType * mask, unsigned int stride = 2);

} // namespace depvr

#endif
