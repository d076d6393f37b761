// Volumes between numpy and ITK (depvrPythonVolume.h).
#include "depvrPythonVolume.h"

#include <cstring>
#include <stdexcept>

namespace py = pybind11;

namespace depvr
{
namespace python
{
VolumeType::Pointer
ImageOverArray(const py::tuple & volume)
{
  if (volume.size() != 4)
    throw std::invalid_argument("depvr._depvr: a volume is (array, origin, spacing, direction)");
  const py::array array = volume[0].cast<py::array>();
  const auto origin = volume[1].cast<std::vector<double>>();
  const auto spacing = volume[2].cast<std::vector<double>>();
  const auto direction = volume[3].cast<std::vector<double>>();
  // The Python layer converts every array to this form; a mismatch here would read the buffer
  // with the wrong layout, so it is refused rather than converted a second time.
  if (!py::isinstance<py::array_t<float>>(array) || array.ndim() != 3 ||
      !(array.flags() & py::array::f_style) || origin.size() != 3 || spacing.size() != 3 || direction.size() != 9)
    throw std::invalid_argument("depvr._depvr: expected a 3D Fortran-ordered float32 array and its LPS geometry");

  auto image = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::PointType o;
  VolumeType::SpacingType s;
  VolumeType::DirectionType d;
  for (unsigned int a = 0; a < 3; ++a)
  {
    region.SetSize(a, static_cast<itk::SizeValueType>(array.shape(a)));
    o[a] = origin[a];
    s[a] = spacing[a];
    for (unsigned int b = 0; b < 3; ++b)
      d(a, b) = direction[3 * a + b];
  }
  image->SetRegions(region);
  image->SetOrigin(o);
  image->SetSpacing(s);
  image->SetDirection(d);
  // The renderer only reads its inputs (ReadRenderInputs: the window and the gradient weighting
  // make new volumes), so a read-only array (a nibabel memory map) is safe to point at.
  auto * buffer = static_cast<float *>(const_cast<void *>(array.data()));
  image->GetPixelContainer()->SetImportPointer(buffer, static_cast<itk::SizeValueType>(array.size()), false);
  return image;
}

AffineTransformType::Pointer
TransformFromMatrix(const py::sequence & matrix)
{
  const auto m = matrix.cast<std::vector<double>>();
  if (m.size() != 16)
    throw std::invalid_argument("depvr._depvr: a transform matrix has 16 numbers");
  auto transform = AffineTransformType::New();
  AffineTransformType::MatrixType linear;
  AffineTransformType::OutputVectorType offset;
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
      linear(r, c) = m[4 * r + c];
    offset[r] = m[4 * r + 3];
  }
  transform->SetMatrix(linear);
  transform->SetOffset(offset);
  return transform;
}

py::array_t<double>
MatrixOfTransform(const AffineTransformType * transform)
{
  py::array_t<double> out({ 4, 4 });
  auto m = out.mutable_unchecked<2>();
  const auto & linear = transform->GetMatrix();
  const auto & offset = transform->GetOffset();
  for (unsigned int r = 0; r < 3; ++r)
  {
    for (unsigned int c = 0; c < 3; ++c)
      m(r, c) = linear(r, c);
    m(r, 3) = offset[r];
    m(3, r) = 0.0;
  }
  m(3, 3) = 1.0;
  return out;
}

py::array_t<float>
ArrayOfVolume(const VolumeType * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const std::vector<py::ssize_t> shape{ static_cast<py::ssize_t>(size[0]), static_cast<py::ssize_t>(size[1]),
                                        static_cast<py::ssize_t>(size[2]) };
  const std::vector<py::ssize_t> strides{ static_cast<py::ssize_t>(sizeof(float)),
                                          static_cast<py::ssize_t>(sizeof(float) * size[0]),
                                          static_cast<py::ssize_t>(sizeof(float) * size[0] * size[1]) };
  py::array_t<float> out(shape, strides);
  std::memcpy(out.mutable_data(), image->GetBufferPointer(), sizeof(float) * size[0] * size[1] * size[2]);
  return out;
}

} // namespace python
} // namespace depvr
