#include "depvrWeightedFusionImageFilter.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

namespace depvr
{
WeightedFusionImageFilter::WeightedFusionImageFilter()
{
  this->SetNumberOfRequiredInputs(2);
  this->DynamicMultiThreadingOn();
}

void
WeightedFusionImageFilter::SetReferenceImage(const RGBAImageType * image)
{
  this->SetNthInput(0, const_cast<RGBAImageType *>(image));
}

void
WeightedFusionImageFilter::SetDependentImage(const RGBAImageType * image)
{
  this->SetNthInput(1, const_cast<RGBAImageType *>(image));
}

void
WeightedFusionImageFilter::DynamicThreadedGenerateData(const OutputImageRegionType & region)
{
  itk::ImageRegionConstIterator<RGBAImageType> ref(this->GetInput(0), region);
  itk::ImageRegionConstIterator<RGBAImageType> dep(this->GetInput(1), region);
  itk::ImageRegionIterator<RGBImageType> out(this->GetOutput(), region);
  for (; !out.IsAtEnd(); ++ref, ++dep, ++out)
  {
    const auto & r = ref.Get();
    const auto & d = dep.Get();
    RGBImageType::PixelType p;
    for (int k = 0; k < 3; ++k)
    {
      const double a = r[k] + (1.0 - r[3]) * m_Background[k];
      const double b = d[k] + (1.0 - d[3]) * m_Background[k];
      const double x = m_ReferenceWeight * a + m_DependentWeight * b;
      p[k] = static_cast<float>(x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x));
    }
    out.Set(p);
  }
}

void
WeightedFusionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceWeight: " << m_ReferenceWeight << '\n'
     << indent << "DependentWeight: " << m_DependentWeight << '\n';
}

} // namespace depvr
