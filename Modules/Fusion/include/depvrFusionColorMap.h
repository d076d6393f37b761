#ifndef depvrFusionColorMap_h
#define depvrFusionColorMap_h

#include "depvrColorScience.h"
#include <iosfwd>
#include <string>

namespace depvr
{
/** The fusion colour maps that turn (reference grey, dependent grey) into a colour, shared by the
 * 3D fusion filters, the 2D slices and the slice panel's colour bar.
 * \ingroup depvrFusion */
struct FusionColorMapEnums
{
  /** The fusion colour maps. */
  enum class ColorMap : uint8_t
  {
    /** HSV fusion (thesis 5.2.3): V = reference grey, H = 240 deg (1 - d); linear RGB. */
    HSV,
    /** The perceptual map (PerceptualFusionColor): CIELAB lightness from the reference, the
     * dependent as hue; sRGB-encoded. */
    Perceptual
  };
};
/** \brief Writes ToString(map).
 * \ingroup depvrFusion */
std::ostream &
operator<<(std::ostream & os, FusionColorMapEnums::ColorMap map);
/** "hsv" or "perceptual", as the command line spells them. */
std::string
ToString(FusionColorMapEnums::ColorMap map);

/** The colour of one pixel by the given map: HSVFusionColor or PerceptualFusionColor of the same
 * arguments (the values a picture stores before rounding to 8 bits). */
RGBColorType
FusionColor(FusionColorMapEnums::ColorMap map, double referenceGrey, double dependentGrey,
            bool dependentDefined, double saturation);

/** The reference grey at which a colour bar shows the map's dependent scale: 1 (full value) for
 * HSV; for the perceptual map the grey of its largest chroma (about 0.87, L* 74), where its hues are
 * most distinct (at 1, L* 85, they are pastel). */
double
ColorBarReferenceGrey(FusionColorMapEnums::ColorMap map);

} // namespace depvr

#endif
