#include "depvrWeightedFusionImageFilter.h"


namespace depvr
{
WeightedFusionImageFilter::OutputPixelType
WeightedFusionImageFilter::FusePixel(const InputPixelType & r, const InputPixelType & d) const
{
  const ColorType & background = this->GetBackground();
  OutputPixelType p;
  for (int k = 0; k < 3; ++k)
  {
    const double a = r[k] + (1.0 - r[3]) * background[k];
    const double b = d[k] + (1.0 - d[3]) * background[k];
    const double x = m_ReferenceWeight * a + m_DependentWeight * b;
    p[k] = static_cast<float>(x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x));
  }
  return p;
}

void
WeightedFusionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ReferenceWeight: " << m_ReferenceWeight << '\n'
     << indent << "DependentWeight: " << m_DependentWeight << '\n';
}

} // namespace depvr
