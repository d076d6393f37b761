#include "depvrWeightedFusionImageFilter.h"


namespace depvr
{
void
WeightedFusionImageFilter::FuseRow(const InputPixelType * reference, const InputPixelType * dependent,
                                   OutputPixelType * output, itk::SizeValueType n) const
{
  // The weighted premultiplied images, composited over the background once: where neither
  // volume shows anything the picture is the background whatever the weights. (Blending the two
  // pictures over the background counted it WR + WD times; for WR + WD = 1 both agree.)
  const ColorType & background = this->GetBackground();
  for (itk::SizeValueType x = 0; x < n; ++x)
  {
    const InputPixelType & r = reference[x];
    const InputPixelType & d = dependent[x];
    const double alpha = m_ReferenceWeight * r[3] + m_DependentWeight * d[3];
    const double transmit = alpha < 1.0 ? 1.0 - alpha : 0.0;
    OutputPixelType & p = output[x];
    for (int k = 0; k < 3; ++k)
    {
      const double v = m_ReferenceWeight * r[k] + m_DependentWeight * d[k] + transmit * background[k];
      p[k] = static_cast<float>(v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v));
    }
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
