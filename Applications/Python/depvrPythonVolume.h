#ifndef depvrPythonVolume_h
#define depvrPythonVolume_h

// Volumes between numpy and ITK for the Python module (depvrPythonModule.cxx). The Python layer
// (depvr/__init__.py) has already turned nibabel's RAS affine into ITK's LPS origin, spacing and
// direction, and the voxels into a float32 array whose first index varies fastest in memory
// (ITK's order); here that array becomes an itk::Image over the same buffer, without a copy.

#include "depvrImageTypes.h"
#include "depvrVolumeIO.h"
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h> // every translation unit: std::vector as Python lists (one ODR view)

namespace depvr
{
namespace python
{
/** An image whose pixel buffer is the array's (not copied, not owned): the caller keeps the
 * array alive while the image is used and drops the image before returning to Python.
 * `volume` is (array, origin[3], spacing[3], direction[9] row-major), LPS mm; the array is
 * float32, 3D, Fortran-contiguous (checked: anything else is a bug of the Python layer). */
VolumeType::Pointer
ImageOverArray(const pybind11::tuple & volume);

/** A 4x4 row-major LPS matrix (16 numbers, reference point -> dependent point) as the transform
 * type the renderer takes. */
AffineTransformType::Pointer
TransformFromMatrix(const pybind11::sequence & matrix);

/** The 4x4 row-major LPS matrix of a linear transform (x' = M x + offset). */
pybind11::array_t<double>
MatrixOfTransform(const AffineTransformType * transform);

/** A copy of a volume's voxels as a Fortran-ordered float32 array (index i fastest). */
pybind11::array_t<float>
ArrayOfVolume(const VolumeType * image);

} // namespace python
} // namespace depvr

#endif
