#ifndef depvrTestVolumes_h
#define depvrTestVolumes_h

// Synthetic volumes, transfer functions and filters that the renderer's tests share: one
// definition instead of a copy per test file.

#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "itkImageRegionIteratorWithIndex.h"
#include <array>
#include <cmath>
#include <cstring>
#include <functional>

namespace depvr
{
namespace testing
{
/** A volume of n voxels with the given spacing, f(index, world point) at the voxel centres;
 * centred on the world origin unless an origin is given. */
inline VolumeType::Pointer
MakeVolumeAt(const std::array<unsigned, 3> & n, const std::array<double, 3> & spacing,
             const std::function<float(const VolumeType::IndexType &, const VolumeType::PointType &)> & f,
             const VolumeType::DirectionType * direction = nullptr, const VolumeType::PointType * origin = nullptr)
{
  auto v = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::SizeType size{ { n[0], n[1], n[2] } };
  region.SetSize(size);
  v->SetRegions(region);
  v->SetSpacing(spacing.data());
  if (direction)
  {
    v->SetDirection(*direction);
  }
  if (origin)
  {
    v->SetOrigin(*origin);
  }
  else
  {
    VolumeType::PointType o;
    for (int a = 0; a < 3; ++a)
    {
      o[a] = -0.5 * (n[a] - 1.0) * spacing[a];
    }
    v->SetOrigin(o);
  }
  v->Allocate();
  itk::ImageRegionIteratorWithIndex<VolumeType> it(v, region);
  for (; !it.IsAtEnd(); ++it)
  {
    VolumeType::PointType p;
    v->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(f(it.GetIndex(), p));
  }
  return v;
}

/** The same with voxel values f(world point). */
inline VolumeType::Pointer
MakeVolume(const std::array<unsigned, 3> & n, const std::array<double, 3> & spacing,
           const std::function<float(const VolumeType::PointType &)> & f,
           const VolumeType::DirectionType * direction = nullptr, const VolumeType::PointType * origin = nullptr)
{
  return MakeVolumeAt(
    n, spacing, [&f](const VolumeType::IndexType &, const VolumeType::PointType & p) { return f(p); }, direction,
    origin);
}

/** Opacity a0 -> a1 per mm and grey g0 -> g1 over values v0 -> v1. */
inline PiecewiseLinearTransferFunction::Pointer
Ramp(double v0, double a0, double v1, double a1, double g0 = 1.0, double g1 = 1.0)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { v0, a0 }, { v1, a1 } });
  f->SetColorPoints({ { v0, { { g0, g0, g0 } } }, { v1, { { g1, g1, g1 } } } });
  return f;
}

/** An unshaded filter on the pair (reference mode without a dependent), seen from `view`. */
inline DependentRenderingImageFilter::Pointer
MakeFilter(const VolumeType * ref, const VolumeType * dep, TransferFunction * rtf, TransferFunction * dtf,
           CameraEnums::View view, unsigned width, unsigned height, double step)
{
  auto camera = Camera::New();
  camera->SetView(view);
  auto f = DependentRenderingImageFilter::New();
  f->SetReferenceImage(ref);
  if (dep)
  {
    f->SetDependentImage(dep);
  }
  else
  {
    f->SetMode(DependentRenderingEnums::Mode::Reference);
  }
  f->SetCamera(camera);
  f->SetReferenceTransferFunction(rtf);
  f->SetDependentTransferFunction(dtf);
  DependentRenderingImageFilter::SizeType size{ { width, height } };
  f->SetSize(size);
  f->SetStep(step);
  f->SetShading(false);
  return f;
}

/** The same seen from the anterior view: rays along +y, screen right +x, up +z. */
inline DependentRenderingImageFilter::Pointer
MakeFilter(const VolumeType * ref, const VolumeType * dep, TransferFunction * rtf, TransferFunction * dtf,
           unsigned width, unsigned height, double step)
{
  return MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, width, height, step);
}

inline itk::RGBAPixel<float>
Pixel(RGBAImageType * image, unsigned i, unsigned j)
{
  RGBAImageType::IndexType idx{ { i, j } };
  return image->GetPixel(idx);
}

inline bool
SameBits(const RGBAImageType * a, const RGBAImageType * b)
{
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  return n == b->GetBufferedRegion().GetNumberOfPixels() &&
         std::memcmp(a->GetBufferPointer(), b->GetBufferPointer(), n * sizeof(itk::RGBAPixel<float>)) == 0;
}

inline bool
SameBits(const FloatImageType * a, const FloatImageType * b)
{
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  return n == b->GetBufferedRegion().GetNumberOfPixels() &&
         std::memcmp(a->GetBufferPointer(), b->GetBufferPointer(), n * sizeof(float)) == 0;
}
/** A transfer function that evaluates another one its own way: Evaluate(value, phong) is
 * evaluate(value, phong, inner), over inner's value range from `lower` (NaN: inner's own lower
 * end). For functions the library's cannot express (colours outside [0,1], rules of its own). */
class WrappedTransferFunction : public TransferFunction
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WrappedTransferFunction);
  using Self = WrappedTransferFunction;
  using Pointer = itk::SmartPointer<Self>;
  using Evaluator = std::function<Classification(double, const PhongParameters &, const TransferFunction &)>;
  itkNewMacro(Self);
  itkTypeMacro(WrappedTransferFunction, TransferFunction);
  void
  Set(const TransferFunction * inner, Evaluator evaluate, double lower = std::nan(""))
  {
    m_Inner = inner;
    m_Evaluate = std::move(evaluate);
    m_Lower = lower;
  }
  Classification
  Evaluate(double value, const PhongParameters & phong) const override
  {
    return m_Evaluate(value, phong, *m_Inner);
  }
  void
  GetValueRange(double & lower, double & upper) const override
  {
    m_Inner->GetValueRange(lower, upper);
    lower = std::isnan(m_Lower) ? lower : m_Lower;
  }

protected:
  WrappedTransferFunction() = default;
  ~WrappedTransferFunction() override = default;

private:
  TransferFunction::ConstPointer m_Inner;
  Evaluator m_Evaluate;
  double m_Lower{ 0.0 };
};

} // namespace testing
} // namespace depvr

#endif
