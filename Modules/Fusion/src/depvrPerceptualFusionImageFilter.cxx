#include "depvrPerceptualFusionImageFilter.h"

#include "depvrPerceptualColorMap.h"

namespace depvr
{
void
PerceptualFusionImageFilter::BeforeThreadedGenerateData()
{
  // The map derives its tables at the first call: here, before the threads start, rather than
  // with every work unit waiting for the first.
  PerceptualLightness(0.0);
}

void
PerceptualFusionImageFilter::FuseRow(const InputPixelType * reference, const InputPixelType * dependent,
                                     OutputPixelType * output, itk::SizeValueType n) const
{
  const ColorType & background = this->GetBackground();
  for (itk::SizeValueType x = 0; x < n; ++x)
  {
    const InputPixelType & r = reference[x];
    const InputPixelType & d = dependent[x];
    const double transmit = 1.0 - r[3];
    const double grey = Luminance(r[0] + transmit * background[0], r[1] + transmit * background[1],
                                  r[2] + transmit * background[2]);
    const bool defined = d[3] > 0.0f;
    const double dependentGrey = defined ? Luminance(d[0], d[1], d[2]) : 0.0;
    const auto rgb = PerceptualFusionColor(grey, dependentGrey, defined, m_Saturation);
    OutputPixelType & p = output[x];
    for (int k = 0; k < 3; ++k)
    {
      p[k] = static_cast<float>(rgb[k] < 0.0 ? 0.0 : (rgb[k] > 1.0 ? 1.0 : rgb[k]));
    }
  }
}

void
PerceptualFusionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Saturation: " << m_Saturation << '\n';
}

} // namespace depvr
