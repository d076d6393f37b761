#include "depvrFusionColorMap.h"

#include "depvrHSVFusionImageFilter.h"
#include "depvrPerceptualColorMap.h"
#include <ostream>

namespace depvr
{
std::string
ToString(FusionColorMapEnums::ColorMap map)
{
  switch (map)
  {
    case FusionColorMapEnums::ColorMap::HSV:
      return "hsv";
    case FusionColorMapEnums::ColorMap::Perceptual:
      return "perceptual";
  }
  return "unknown";
}

std::ostream &
operator<<(std::ostream & os, FusionColorMapEnums::ColorMap map)
{
  return os << ToString(map);
}

RGBColorType
FusionColor(FusionColorMapEnums::ColorMap map, double referenceGrey, double dependentGrey,
            bool dependentDefined, double saturation)
{
  if (map == FusionColorMapEnums::ColorMap::Perceptual)
  {
    return PerceptualFusionColor(referenceGrey, dependentGrey, dependentDefined, saturation);
  }
  return HSVFusionColor(referenceGrey, dependentGrey, dependentDefined, saturation);
}

double
ColorBarReferenceGrey(FusionColorMapEnums::ColorMap map)
{
  if (map != FusionColorMapEnums::ColorMap::Perceptual)
    return 1.0;
  static const double grey = []
  {
    // The largest chroma on a grid of 1/1000 in r (the chroma table's resolution is finer).
    double best = 1.0, chroma = -1.0;
    for (int i = 0; i <= 1000; ++i)
    {
      const double r = i / 1000.0;
      const double c = PerceptualChroma(PerceptualLightness(r));
      if (c > chroma)
        chroma = c, best = r;
    }
    return best;
  }();
  return grey;
}

} // namespace depvr
