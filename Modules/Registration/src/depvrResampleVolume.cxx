#include "depvrResampleVolume.h"

#include "itkBSplineInterpolateImageFunction.h"
#include "itkIdentityTransform.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkNearestNeighborInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include <stdexcept>

namespace depvr
{
std::ostream &
operator<<(std::ostream & os, InterpolationEnums::Interpolator interpolator)
{
  switch (interpolator)
  {
    case InterpolationEnums::Interpolator::Linear:
      return os << "linear";
    case InterpolationEnums::Interpolator::BSpline:
      return os << "bspline";
    case InterpolationEnums::Interpolator::Nearest:
      return os << "nearest";
  }
  return os;
}

InterpolationEnums::Interpolator
InterpolatorFromString(const std::string & name)
{
  if (name == "linear")
    return InterpolationEnums::Interpolator::Linear;
  if (name == "bspline")
    return InterpolationEnums::Interpolator::BSpline;
  if (name == "nearest")
    return InterpolationEnums::Interpolator::Nearest;
  throw std::invalid_argument("unknown interpolation '" + name + "' (expected linear, bspline or nearest)");
}

VolumeType::Pointer
ResampleVolume(const VolumeType * moving, const VolumeType * fixedGrid,
               const itk::MatrixOffsetTransformBase<double, 3, 3> * fixedToMoving,
               InterpolationEnums::Interpolator interpolator)
{
  using ResampleType = itk::ResampleImageFilter<VolumeType, VolumeType, double>;
  auto resample = ResampleType::New();
  resample->SetInput(moving);
  resample->SetOutputParametersFromImage(fixedGrid);
  resample->SetDefaultPixelValue(0.0f);
  if (fixedToMoving)
  {
    resample->SetTransform(fixedToMoving);
  }
  else
  {
    resample->SetTransform(itk::IdentityTransform<double, 3>::New());
  }
  switch (interpolator)
  {
    case InterpolationEnums::Interpolator::Linear:
      resample->SetInterpolator(itk::LinearInterpolateImageFunction<VolumeType, double>::New());
      break;
    case InterpolationEnums::Interpolator::BSpline:
    {
      auto bspline = itk::BSplineInterpolateImageFunction<VolumeType, double, float>::New();
      bspline->SetSplineOrder(3);
      resample->SetInterpolator(bspline);
      break;
    }
    case InterpolationEnums::Interpolator::Nearest:
      resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<VolumeType, double>::New());
      break;
  }
  resample->Update();
  VolumeType::Pointer out = resample->GetOutput();
  out->DisconnectPipeline();
  return out;
}

} // namespace depvr
