#ifndef depvrVTKImageConversion_h
#define depvrVTKImageConversion_h

// Conversions between depvr's ITK images and vtkImageData, for the VTK bridge
// (vtkDependentRenderingFilter) and for applications that hold their volumes in VTK.

#include "depvrImageTypes.h"
#include "vtkImageData.h"
#include "vtkSmartPointer.h"

namespace depvr
{
/** \brief A volume as vtkImageData (one float component), with its geometry: origin, spacing and
 * direction (VTK 9's vtkImageData::GetDirectionMatrix) equal to the ITK image's, bit for bit.
 *
 * Written on ITK's itk::VTKImageExport and VTK's vtkImageImport; the voxels are copied once (the
 * result owns them and outlives the volume). Coordinates are not converted: the bridge treats
 * VTK world coordinates as LPS millimetres, as ITK's physical space (vtkImageData has no
 * anatomical convention; an application that works in RAS flips x and y itself).
 * \ingroup depvrVTKBridge
 * \sa VolumeFromVTK, vtkDependentRenderingFilter */
vtkSmartPointer<vtkImageData>
VolumeToVTK(const VolumeType * volume);

/** \brief A vtkImageData of one scalar component as a float volume with the same origin, spacing
 * and direction (written on vtkImageExport and ITK's itk::VTKImageImport; voxels of another
 * scalar type are cast to float; one copy). An extent that does not start at 0 gives a volume
 * whose region starts at index 0 and whose origin is the extent's first voxel. Throws std::invalid_argument for an image that is
 * empty or has more than one component.
 * \ingroup depvrVTKBridge
 * \sa VolumeToVTK */
VolumeType::Pointer
VolumeFromVTK(vtkImageData * image);

/** \brief A picture (8-bit RGB, row 0 at the top as in depvr's PNG files) as 3-component
 * unsigned char vtkImageData with VTK's row order (row 0 at the bottom, as vtkPNGReader reads the
 * same PNG file), spacing the picture's spacing, origin 0.
 * \ingroup depvrVTKBridge */
vtkSmartPointer<vtkImageData>
PictureToVTK(const PictureType * picture);

/** \brief An intermediate image (premultiplied linear RGBA, float) as 4-component float
 * vtkImageData in VTK's row order (row 0 at the bottom).
 * \ingroup depvrVTKBridge */
vtkSmartPointer<vtkImageData>
RGBAToVTK(const RGBAImageType * image);

/** \brief A float map (e.g. the termination depth, mm; NaN where a ray terminates nowhere) as
 * 1-component float vtkImageData in VTK's row order (row 0 at the bottom).
 * \ingroup depvrVTKBridge */
vtkSmartPointer<vtkImageData>
MapToVTK(const FloatImageType * image);

} // namespace depvr

#endif
