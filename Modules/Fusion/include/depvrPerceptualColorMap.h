#ifndef depvrPerceptualColorMap_h
#define depvrPerceptualColorMap_h

#include "depvrColorScience.h"

namespace depvr
{
/** The perceptual fusion colour map (thesis outlook 6.2.3; docs/conventions.md, "Perceptual
 * fusion"): a bivariate map in CIELAB (D65) whose two channels can be read apart.
 *
 * - Lightness from the reference grey r only: L* = L(r), rising from 0 (r = 0, black) to
 *   kPerceptualLightnessMax (r = 1), spaced so that equal steps of r are equal CIEDE2000 steps.
 * - The dependent grey level d moves the colour along a hue path of constant lightness and
 *   chroma: the hue angle falls from kPerceptualHueLowDegrees (blue, d = 0) through green to
 *   kPerceptualHueHighDegrees (red, d = 1), spaced so that equal steps of d are equal CIEDE2000
 *   steps at every r.
 * - The chroma at lightness L is kPerceptualChromaFraction of the largest chroma that keeps every
 *   hue of the path inside the sRGB cube at L: no colour of the map is clipped.
 * - Where the dependent is undefined the colour is the grey of the same lightness (chroma 0).
 *
 * The colours are sRGB-encoded (display) values, not linear RGB: a picture of them, mapped to
 * 0..255 by rounding as every depvr picture is, is an sRGB PNG whose CIELAB values are the map's.
 * The spacing tables are derived from these definitions once, at the first call (a few tens of
 * milliseconds); every function is then a pure function of its arguments.
 *
 * \sa HSVFusionColor, PerceptualFusionImageFilter, MeasureFusionColorMap
 */

/** L* at reference grey 1. Below 100 so that the top of the lightness range keeps a chroma (about
 * 22) that tells the dependent apart; CIELAB's white would leave no chroma at all. */
constexpr double kPerceptualLightnessMax = 85.0;
/** The chroma used, as a fraction of the largest in-gamut chroma common to the path's hues: a
 * margin for the piecewise-linear chroma table and for rounding to 8 bits. */
constexpr double kPerceptualChromaFraction = 0.95;
/** CIELAB hue angle (degrees) at dependent grey 0: blue. */
constexpr double kPerceptualHueLowDegrees = 285.0;
/** CIELAB hue angle (degrees) at dependent grey 1: red, reached by decreasing the hue through
 * cyan, green and yellow (an arc of 250 degrees), the order of the HSV fusion. */
constexpr double kPerceptualHueHighDegrees = 35.0;

/** L* of reference grey r (clamped to [0,1]; NaN as 0): 0 at r = 0, kPerceptualLightnessMax at 1. */
double
PerceptualLightness(double referenceGrey);

/** The map's chroma C* at lightness L* (saturation 1), for L* in [0, kPerceptualLightnessMax] (clamped
 * to it; NaN as 0); 0 at L* = 0. */
double
PerceptualChroma(double lightness);

/** The hue angle in degrees, in [0, 360), of dependent grey d at reference grey r (both clamped). */
double
PerceptualHueDegrees(double referenceGrey, double dependentGrey);

/** The map's CIELAB colour: (L(r), s C(L) cos h, s C(L) sin h) where the dependent is defined,
 * (L(r), 0, 0) where not; s = saturation clamped to [0,1] (NaN as 0). */
LabColorType
PerceptualFusionLab(double referenceGrey, double dependentGrey, bool dependentDefined, double saturation);

/** The same colour as sRGB-encoded values, unclamped (in [0,1] by construction; the colour-map
 * metrics measure how far any leaves). */
RGBColorType
PerceptualFusionColor(double referenceGrey, double dependentGrey, bool dependentDefined, double saturation);

} // namespace depvr

#endif
