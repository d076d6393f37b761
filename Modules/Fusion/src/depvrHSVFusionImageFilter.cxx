#include "depvrHSVFusionImageFilter.h"

#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
double
Clamp01(double x)
{
  return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
}

// The bodies of HSVToRGB and HSVFusionColor, for the filter's row loop to inline.
inline std::array<double, 3>
ToRGB(double hue, double s, double v)
{
  // fmod is exact, and so are its shortcuts here: x itself below the modulus, and hp - 2 or
  // hp - 4 on [2, 6) (Sterbenz). The fused hues (0 to 240) all take them: two fmod calls were a
  // third of a fused pixel's cost.
  double h = hue >= 0.0 && hue < 360.0 ? hue : std::fmod(hue, 360.0);
  if (h < 0.0)
  {
    h += 360.0;
  }
  const double c = v * s;
  const double hp = h / 60.0;
  double wrapped;
  if (hp >= 0.0 && hp < 2.0)
  {
    wrapped = hp;
  }
  else if (hp >= 2.0 && hp < 4.0)
  {
    wrapped = hp - 2.0;
  }
  else if (hp >= 4.0 && hp < 6.0)
  {
    wrapped = hp - 4.0;
  }
  else
  {
    wrapped = std::fmod(hp, 2.0);
  }
  const double x = c * (1.0 - std::abs(wrapped - 1.0));
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hp) % 6)
  {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  const double m = v - c;
  return { { r + m, g + m, b + m } };
}

inline std::array<double, 3>
FusionColor(double value, double dependentGrey, bool dependentDefined, double saturation)
{
  const double v = std::isnan(value) ? 0.0 : Clamp01(value);
  const double g = std::isnan(dependentGrey) ? 0.0 : Clamp01(dependentGrey);
  const double s = dependentDefined ? Clamp01(saturation) : 0.0;
  if (s == 0.0)
  {
    // Grey, whatever the hue: the conversion's chroma and its parts are 0, so each channel is
    // 0 + v (which makes -0 +0). A shortcut for the pixels (about half of a 3D picture's) where
    // the dependent is undefined.
    const double grey = 0.0 + v;
    return { { grey, grey, grey } };
  }
  return ToRGB(240.0 * (1.0 - g), s, v);
}
} // namespace

std::array<double, 3>
HSVToRGB(double hue, double s, double v)
{
  return ToRGB(hue, s, v);
}

std::array<double, 3>
HSVFusionColor(double value, double dependentGrey, bool dependentDefined, double saturation)
{
  return FusionColor(value, dependentGrey, dependentDefined, saturation);
}

void
HSVFusionImageFilter::FuseRow(const InputPixelType * reference, const InputPixelType * dependent,
                              OutputPixelType * output, itk::SizeValueType n) const
{
  const ColorType & background = this->GetBackground();
  for (itk::SizeValueType x = 0; x < n; ++x)
  {
    const InputPixelType & r = reference[x];
    const InputPixelType & d = dependent[x];
    const double transmit = 1.0 - r[3];
    const double value = Luminance(r[0] + transmit * background[0], r[1] + transmit * background[1],
                                   r[2] + transmit * background[2]);
    // The dependent's grey level only where it is defined: elsewhere the hue is not used.
    const bool defined = d[3] > 0.0f;
    const double grey = defined ? Luminance(d[0], d[1], d[2]) : 0.0;
    const auto rgb = FusionColor(value, grey, defined, m_Saturation);
    OutputPixelType & p = output[x];
    p[0] = static_cast<float>(rgb[0]);
    p[1] = static_cast<float>(rgb[1]);
    p[2] = static_cast<float>(rgb[2]);
  }
}

void
HSVFusionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Saturation: " << m_Saturation << '\n';
}

} // namespace depvr
