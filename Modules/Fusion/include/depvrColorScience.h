#ifndef depvrColorScience_h
#define depvrColorScience_h

#include <array>
#include <cstdint>
#include <iosfwd>

namespace depvr
{
/** CIELAB (L*, a*, b*), D65 white: what the perceptual fusion map is built in and what the
 * colour-map metrics measure (docs/conventions.md, "Perceptual fusion"). */
using LabColorType = std::array<double, 3>;
/** Three colour components: linear RGB or sRGB-encoded (gamma) RGB, as each function says. */
using RGBColorType = std::array<double, 3>;

/** IEC 61966-2-1 sRGB transfer function: linear component in [0,1] -> encoded (display) value. */
double
SRGBEncode(double linear);
/** Its inverse: encoded (display) value in [0,1] -> linear component. */
double
SRGBDecode(double encoded);

/** Linear sRGB (Rec. 709 primaries, D65) -> CIELAB relative to the D65 white (Y = 1). */
LabColorType
LinearRGBToLab(const RGBColorType & linear);
/** CIELAB -> linear sRGB; components outside [0,1] are returned as they are (out of gamut). */
RGBColorType
LabToLinearRGB(const LabColorType & lab);
/** sRGB-encoded values (a PNG's bytes / 255) -> CIELAB. */
LabColorType
SRGBToLab(const RGBColorType & encoded);
/** CIELAB -> sRGB-encoded values, unclamped (out-of-gamut components leave [0,1]). */
RGBColorType
LabToSRGB(const LabColorType & lab);

/** The relative luminance Y (white 1) of CIELAB lightness L*: the grey of lightness L* has
 * linear RGB (Y, Y, Y). */
double
LightnessToLuminance(double lightness);

/** CIEDE2000 colour difference (CIE 142-2001), parametric factors kL = kC = kH = 1, written as in
 * Sharma, Wu and Dalal, Color Res. Appl. 30 (2005) 21-30, equations (1)-(22), which the tests check
 * with the paper's 34 test pairs. */
double
CIEDE2000(const LabColorType & first, const LabColorType & second);

/** Largest chroma C* such that (L*, C* cos h, C* sin h) lies inside the sRGB cube, for L* in [0,100]
 * and the hue angle h in degrees; 0 at L* = 0 and L* = 100. Found by bisection to 1e-7. */
double
MaxSRGBChroma(double lightness, double hueDegrees);

/** \brief Dichromacies simulated by Machado, Oliveira and Fernandes (IEEE TVCG 15(6), 2009).
 * \ingroup depvrFusion */
struct ColorVisionEnums
{
  /** The three dichromacies. */
  enum class Deficiency : uint8_t
  {
    /** No long-wavelength (red) cones. */
    Protanopia,
    /** No medium-wavelength (green) cones. */
    Deuteranopia,
    /** No short-wavelength (blue) cones. */
    Tritanopia
  };
};
/** \brief Writes the deficiency's name.
 * \ingroup depvrFusion */
std::ostream &
operator<<(std::ostream & os, ColorVisionEnums::Deficiency deficiency);

/** Machado et al. (2009) simulation matrix at severity 1 (their table of precomputed matrices),
 * row major, to be applied to linear RGB. */
const std::array<std::array<double, 3>, 3> &
MachadoMatrix(ColorVisionEnums::Deficiency deficiency);

/** What a dichromat sees of an sRGB-encoded colour: decode, apply the Machado matrix to linear RGB,
 * clamp to [0,1] (the matrices can leave the cube slightly), return linear RGB. */
RGBColorType
SimulateColorVisionDeficiency(const RGBColorType & encoded, ColorVisionEnums::Deficiency deficiency);

} // namespace depvr

#endif
