#ifndef depvrForegroundMask_h
#define depvrForegroundMask_h

#include "depvrImageTypes.h"
#include "itkImage.h"
#include "itkImageMaskSpatialObject.h"
#include "itkPoint.h"

namespace depvr {
/** A binary mask volume: 1 inside, 0 outside. */
using MaskImageType = itk::Image<unsigned char, 3>;
/** A mask as the registration metric takes it. */
using MaskSpatialObjectType = itk::ImageMaskSpatialObject<3>;

/** \brief Where a registration looks: the foreground of a volume and its centre of mass.
 *
 * Foreground: the finite voxels above the background threshold of EstimateBackground (the
 * background level plus 5 times its noise for a noisy image, the background level, usually 0,
 * otherwise), so that a PET's or a whole-head MRI's background noise neither pulls the centre of
 * mass nor feeds the metric. The mask is kept on a grid of cells of about CellMm (a whole number
 * of voxels per cell, the volume's orientation) and dilated by one cell, so that it holds the
 * object's edge with a margin of one to two cells (the edge is where most of the alignment
 * information of a blurred PET lies) at a fraction of the memory.
 * \ingroup depvrRegistration
 * \sa ComputeForegroundMask, MaskFromVolume, RigidRegistration
 */
struct ForegroundMask
{
  /** The mask on its grid of coarse cells: 1 inside, 0 outside. */
  MaskImageType::Pointer Image;          // 1 inside (coarse cells), 0 outside
  /** The same mask, as the metric's spatial object. */
  MaskSpatialObjectType::Pointer Object; // the same, as the metric's mask
  /** Centre of mass of the foreground, LPS in mm, each voxel weighted by its value above the threshold. */
  itk::Point<double, 3> CentreOfMass;    // of the foreground, intensity above the threshold as weight
  /** The background threshold, in the volume's units: the foreground is above it. */
  double Threshold = 0.0;                // the foreground is above it
  /** Voxels of the volume above the threshold. */
  std::size_t ForegroundVoxels = 0;      // of the volume, above the threshold
  /** Fraction (0 to 1) of the volume's voxels whose centre lies in the mask. */
  double InsideFraction = 0.0;           // of the volume's voxels whose centre lies in the mask
};

/** \brief The automatic mask of image (see ForegroundMask). An image without foreground voxels gives an
 * empty mask (ForegroundVoxels 0) and the centre of its domain. cellMm: the cell size in mm
 * (default 4).
 * \ingroup depvrRegistration */
ForegroundMask ComputeForegroundMask(const VolumeType * image, double cellMm = 4.0);

/** \brief A mask given by the user: the voxels of mask above 0, on its own grid (any grid: it is looked
 * up in physical space), with the centre of mass of image's voxels inside it, weighted by their
 * value above image's background threshold.
 * \ingroup depvrRegistration */
ForegroundMask MaskFromVolume(const VolumeType * mask, const VolumeType * image);

} // namespace depvr

#endif
