#include "depvrWindowLevelImageFilter.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include <cmath>
#include <stdexcept>

namespace depvr
{
std::ostream &
operator<<(std::ostream & os, WindowLevelEnums::Mode mode)
{
  return os << (mode == WindowLevelEnums::Mode::Clamp ? "clamp" : "zero");
}

WindowLevelEnums::Mode
WindowLevelModeFromString(const std::string & name)
{
  if (name == "clamp")
    return WindowLevelEnums::Mode::Clamp;
  if (name == "zero")
    return WindowLevelEnums::Mode::ZeroOutside;
  throw std::invalid_argument("unknown window mode '" + name + "' (expected clamp or zero)");
}

template <typename TImage>
WindowLevelImageFilter<TImage>::WindowLevelImageFilter()
{
  this->DynamicMultiThreadingOn();
}

template <typename TImage>
double
WindowLevelImageFilter<TImage>::Map(double v, double lower, double upper, ModeEnum mode)
{
  if (std::isnan(v))
    return v;
  if (v < lower)
    return 0.0;
  if (v > upper)
    return mode == ModeEnum::Clamp ? 1.0 : 0.0;
  return (v - lower) / (upper - lower);
}

template <typename TImage>
void
WindowLevelImageFilter<TImage>::BeforeThreadedGenerateData()
{
  if (!(m_Upper > m_Lower) || !std::isfinite(m_Lower) || !std::isfinite(m_Upper))
  {
    itkExceptionMacro("window [" << m_Lower << ", " << m_Upper << "] must have finite bounds, lower < upper");
  }
}

template <typename TImage>
void
WindowLevelImageFilter<TImage>::DynamicThreadedGenerateData(const RegionType & region)
{
  itk::ImageRegionConstIterator<TImage> in(this->GetInput(), region);
  itk::ImageRegionIterator<TImage> out(this->GetOutput(), region);
  for (; !in.IsAtEnd(); ++in, ++out)
  {
    out.Set(static_cast<typename TImage::PixelType>(Map(in.Get(), m_Lower, m_Upper, m_Mode)));
  }
}

template <typename TImage>
void
WindowLevelImageFilter<TImage>::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Lower: " << m_Lower << "\n" << indent << "Upper: " << m_Upper << "\n";
  os << indent << "Mode: " << m_Mode << "\n";
}

template class WindowLevelImageFilter<itk::Image<float, 2>>;
template class WindowLevelImageFilter<itk::Image<float, 3>>;

itk::Image<float, 3>::Pointer
ApplyWindowLevel(const itk::Image<float, 3> * image, double lower, double upper, WindowLevelEnums::Mode mode)
{
  auto filter = WindowLevelImageFilter<itk::Image<float, 3>>::New();
  filter->SetInput(image);
  filter->SetLower(lower);
  filter->SetUpper(upper);
  filter->SetMode(mode);
  filter->Update();
  itk::Image<float, 3>::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}

} // namespace depvr
