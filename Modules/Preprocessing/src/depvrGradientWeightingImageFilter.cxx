#include "depvrGradientWeightingImageFilter.h"

#include "depvrVolumeStatistics.h"
#include "itkGradientMagnitudeImageFilter.h"
#include "itkGradientMagnitudeRecursiveGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include <cmath>

namespace depvr
{
GradientWeightingImageFilter::GradientWeightingImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

void
GradientWeightingImageFilter::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  for (unsigned int i = 0; i < this->GetNumberOfIndexedInputs(); ++i)
  {
    if (auto * input = const_cast<VolumeType *>(this->GetInput(i)))
      input->SetRequestedRegionToLargestPossibleRegion(); // the normalisation is global
  }
}

namespace
{
struct Bounds
{
  double Minimum, Scale; // N(x) = (x - Minimum) * Scale
};

Bounds
Normalisation(const VolumeType * image)
{
  double lo, hi;
  FiniteRange(image, lo, hi);
  if (std::isnan(lo) || !(hi > lo))
    return { std::isnan(lo) ? 0.0 : lo, 0.0 };
  return { lo, 1.0 / (hi - lo) };
}
} // namespace

void
GradientWeightingImageFilter::GenerateData()
{
  if (!(m_SigmaMm >= 0.0) || !std::isfinite(m_SigmaMm))
  {
    itkExceptionMacro("SigmaMm must be a non-negative number of mm");
  }
  const VolumeType * reference = this->GetInput(0);
  const VolumeType * value = this->GetNumberOfIndexedInputs() > 1 ? this->GetInput(1) : nullptr;
  if (value && value->GetLargestPossibleRegion() != reference->GetLargestPossibleRegion())
  {
    itkExceptionMacro("the value image must be on the reference's grid");
  }

  VolumeType::Pointer gradient;
  // Recursive Gaussians need four voxels along each axis; thinner images use central differences.
  const auto size = reference->GetLargestPossibleRegion().GetSize();
  const bool thin = size[0] < 4 || size[1] < 4 || size[2] < 4;
  if (m_SigmaMm > 0.0 && !thin)
  {
    auto filter = itk::GradientMagnitudeRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
    filter->SetInput(reference);
    filter->SetSigma(m_SigmaMm);
    filter->Update();
    gradient = filter->GetOutput();
  }
  else
  {
    auto filter = itk::GradientMagnitudeImageFilter<VolumeType, VolumeType>::New();
    filter->SetInput(reference);
    filter->SetUseImageSpacing(true);
    filter->Update();
    gradient = filter->GetOutput();
  }
  const Bounds g = Normalisation(gradient);
  const Bounds v = value ? Bounds{ 0.0, 1.0 } : Normalisation(reference);
  double lo, hi;
  FiniteRange(gradient, lo, hi);
  m_GradientMaximum = std::isnan(hi) ? 0.0 : hi;

  VolumeType * output = this->GetOutput();
  output->SetBufferedRegion(output->GetRequestedRegion());
  output->Allocate();
  const VolumeType * valueImage = value ? value : reference;
  const double w = m_Weight;
  itk::MultiThreaderBase::Pointer threader = this->GetMultiThreader();
  threader->ParallelizeImageRegion<3>(
    output->GetRequestedRegion(),
    [&](const VolumeType::RegionType & region) {
      itk::ImageRegionConstIterator<VolumeType> vi(valueImage, region), gi(gradient, region);
      itk::ImageRegionIterator<VolumeType> out(output, region);
      for (; !out.IsAtEnd(); ++vi, ++gi, ++out)
      {
        const double nv = (vi.Get() - v.Minimum) * v.Scale;
        const double ng = (gi.Get() - g.Minimum) * g.Scale;
        out.Set(static_cast<float>((1.0 - w) * (v.Scale == 0.0 && !value ? 0.0 : nv) + w * ng));
      }
    },
    this);
}

void
GradientWeightingImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Weight: " << m_Weight << "\n" << indent << "SigmaMm: " << m_SigmaMm << "\n";
}

} // namespace depvr
