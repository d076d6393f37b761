#ifndef depvrOutlierMask_h
#define depvrOutlierMask_h

#include "depvrForegroundMask.h"
#include "depvrImageTypes.h"
#include "itkTransform.h"

namespace depvr {
/** \brief The fixed mask without the regions whose intensity pair is an outlier of the joint
 * distribution (ComputeOutlierMask).
 * \ingroup depvrRegistration */
struct OutlierMask
{
  /** The kept part of the fixed mask, on a grid of about 2 mm (every few fixed voxels along each
   * axis; the fixed grid along axes of 1 mm or coarser voxels). */
  ForegroundMask Mask;
  /** Fixed-mask voxels evaluated (those that map inside the moving volume). */
  std::size_t Voxels = 0;
  /** Of them, the voxels excluded. */
  std::size_t Excluded = 0;
  /** Mean pointwise mutual information (nats) of the voxels evaluated, and of those excluded. */
  double MeanPMI = 0.0;
  /** Mean pointwise mutual information of the excluded voxels. */
  double MeanExcludedPMI = 0.0;
};

/** \brief Pointwise mutual information outlier rejection: at transform (fixed point -> moving
 * point), each voxel x of fixed inside mask gets PMI(x) = log p(f, m) / (p(f) p(m)) of its pair
 * (f, m) = (fixed(x), moving(T x)) in the joint histogram (bins x bins, over the pairs' range) of
 * all those voxels. PMI is smoothed by a Gaussian of sigmaMm (normalised over the mask, so that
 * its edge is not pulled down), and the voxels whose smoothed PMI lies in the lowest fraction
 * are excluded: a region whose uptake does not follow the fixed image's tissue classes (a
 * hypometabolic lobe, a tumour) pulls mutual information's optimum towards aligning it; the
 * smoothing keeps noise speckle, which is not spatially coherent, from being cut. A fixed volume
 * whose analysis grid has fewer than 4 voxels along an axis is too thin to smooth: nothing is
 * evaluated (Voxels 0) and nothing excluded.
 * \ingroup depvrRegistration */
OutlierMask ComputeOutlierMask(const VolumeType * fixed, const VolumeType * moving, const ForegroundMask & mask,
                               const itk::Transform<double, 3, 3> * transform, unsigned int bins, double fraction,
                               double sigmaMm);

} // namespace depvr

#endif
