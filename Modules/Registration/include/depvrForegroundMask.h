#ifndef depvrForegroundMask_h
#define depvrForegroundMask_h

#include "depvrImageTypes.h"
#include "itkImage.h"
#include "itkImageMaskSpatialObject.h"
#include "itkPoint.h"

namespace depvr {
using MaskImageType = itk::Image<unsigned char, 3>;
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
 */
struct ForegroundMask
{
  MaskImageType::Pointer Image;          // 1 inside (coarse cells), 0 outside
  MaskSpatialObjectType::Pointer Object; // the same, as the metric's mask
  itk::Point<double, 3> CentreOfMass;    // of the foreground, intensity above the threshold as weight
  double Threshold = 0.0;                // the foreground is above it
  std::size_t ForegroundVoxels = 0;      // of the volume, above the threshold
  double InsideFraction = 0.0;           // of the volume's voxels whose centre lies in the mask
};

/** The automatic mask of image (see ForegroundMask). An image without foreground voxels gives an
 * empty mask (ForegroundVoxels 0) and the centre of its domain. */
ForegroundMask ComputeForegroundMask(const VolumeType * image, double cellMm = 4.0);

/** A mask given by the user: the voxels of mask above 0, on its own grid (any grid: it is looked
 * up in physical space), with the centre of mass of image's voxels inside it, weighted by their
 * value above image's background threshold. */
ForegroundMask MaskFromVolume(const VolumeType * mask, const VolumeType * image);

} // namespace depvr

#endif
