#ifndef depvrColorMapMetrics_h
#define depvrColorMapMetrics_h

#include "depvrColorScience.h"
#include <functional>

namespace depvr
{
/** Points per axis of the measurement grid of (reference grey r, dependent grey d) in [0,1]^2. */
constexpr unsigned int kColorMapGridSize = 101;
/** The steps compared, in grid points: 10 of 100, i.e. 0.1 of r or d. */
constexpr unsigned int kColorMapStep = 10;
/** The dependent steps' coefficient of variation is taken over r in [this, 1]: towards black the
 * chroma, and with it every step of d, goes to 0 and 8-bit rounding dominates. */
constexpr double kColorMapDependentStepMinimumReference = 0.2;

/** What MeasureFusionColorMap reports (docs/conventions.md, "Measuring a fusion map"). Colour
 * differences are CIEDE2000 of the map's 8-bit colours read as sRGB.
 * \ingroup depvrFusion
 * \sa MeasureFusionColorMap */
struct ColorMapMetrics
{
  /** Max over r of the range of L* as d sweeps [0,1]; and the r where it is largest. */
  double LightnessLeak{ 0.0 };
  /** The r (reference grey, 0 to 1) where LightnessLeak is largest. */
  double LightnessLeakReference{ 0.0 };
  /** Coefficient of variation (population standard deviation / mean) of the CIEDE2000 between
   * (r, d) and (r, d + 0.1) over the grid's d, max over r in [0.2, 1]; the r of the max; the mean
   * step over all those r. */
  double DependentStepCV{ 0.0 };
  /** The r where DependentStepCV is largest. */
  double DependentStepCVReference{ 0.0 };
  /** The mean CIEDE2000 of a dependent step of 0.1 over r in [0.2, 1]. */
  double DependentStepMean{ 0.0 };
  /** The same for steps (r, d) -> (r + 0.1, d) over r in [0,1], max over d; the d of the max. */
  double ReferenceStepCV{ 0.0 };
  /** The d (dependent grey, 0 to 1) where ReferenceStepCV is largest. */
  double ReferenceStepCVDependent{ 0.0 };
  /** The mean CIEDE2000 of a reference step of 0.1. */
  double ReferenceStepMean{ 0.0 };
  /** The same for the grey of the undefined dependent (the map at defined = false): how evenly the
   * reference alone is spaced where there is no dependent. */
  double GreyStepCV{ 0.0 };
  /** The farthest any component of the map (before rounding) lies outside [0,1], in units of the
   * component (1/255 is one 8-bit step). */
  double MaxClip{ 0.0 };
  /** \var ColorMapMetrics::DeuteranopiaEndpointsReference
   * The r of DeuteranopiaEndpoints' min. */
  /** Min over r in [0.2, 1] of the CIEDE2000 between d = 0 and d = 1 as a deuteranope and a
   * protanope see them (Machado et al. 2009, severity 1), and the r of the min. */
  double DeuteranopiaEndpoints{ 0.0 }, DeuteranopiaEndpointsReference{ 0.0 };
  /** \var ColorMapMetrics::ProtanopiaEndpointsReference
   * The r of ProtanopiaEndpoints' min. */
  /** The same as DeuteranopiaEndpoints for a protanope. */
  double ProtanopiaEndpoints{ 0.0 }, ProtanopiaEndpointsReference{ 0.0 };
  /** \var ColorMapMetrics::ProtanopiaMinStep
   * The same as DeuteranopiaMinStep for a protanope. */
  /** Min over r in [0.2, 1] and d of the simulated CIEDE2000 of a step of 0.1 in d: where the path
   * folds for a dichromat (two values 0.1 apart look alike). */
  double DeuteranopiaMinStep{ 0.0 }, ProtanopiaMinStep{ 0.0 };
};

/** A fusion map as measured: (r, d, dependent defined) -> the picture's components before
 * rounding to 8 bits. */
using FusionColorMapFunction =
  std::function<RGBColorType(double referenceGrey, double dependentGrey, bool dependentDefined)>;

/** Measures a fusion map on the kColorMapGridSize^2 grid: each colour is rounded to 8 bits as a
 * picture is (ToByte) and read as sRGB (CIELAB D65), because every viewer shows a PNG as sRGB. All
 * figures but GreyStepCV are of the dependent defined.
 *
 * \sa PerceptualFusionColor, HSVFusionColor */
ColorMapMetrics
MeasureFusionColorMap(const FusionColorMapFunction & map);

} // namespace depvr

#endif
