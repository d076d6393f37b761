#include "depvrFusionColorMap.h"

#include "depvrHSVFusionImageFilter.h"
#include "depvrPerceptualColorMap.h"
#include <ostream>

namespace depvr {
std::string ToString(FusionColorMapEnums::ColorMap map)
{
  switch (map) {
    case FusionColorMapEnums::ColorMap::HSV:
      return "hsv";
    case FusionColorMapEnums::ColorMap::Perceptual:
      return "perceptual";
  }
  return "unknown";
}

std::ostream & operator<<(std::ostream & os, FusionColorMapEnums::ColorMap map)
{
  return os << ToString(map);
}

RGBColorType FusionColor(FusionColorMapEnums::ColorMap map,
                         double referenceGrey,
                         double dependentGrey,
                         bool dependentDefined,
                         double saturation)
{
  if (map == FusionColorMapEnums::ColorMap::Perceptual) {
    return PerceptualFusionColor(referenceGrey, dependentGrey, dependentDefined, saturation);
  }
  return HSVFusionColor(referenceGrey, dependentGrey, dependentDefined, saturation);
}

} // namespace depvr
