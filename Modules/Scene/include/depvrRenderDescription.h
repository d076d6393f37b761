#ifndef depvrRenderDescription_h
#define depvrRenderDescription_h

#include "depvrDependentRenderingImageFilter.h"
#include "depvrGradientWeightingImageFilter.h"
#include "depvrImageTypes.h"
#include "depvrVolumeIO.h"
#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace depvr
{
/** The front ends that render: `depvr render` (a picture and its files), `depvr bench` (a
 * turntable, no outputs of the description's), `depvr pick` (one pixel's ray), `depvr view` (the
 * interactive viewer: every option of render but its output files). An option of the table
 * (depvrRenderOptionTable.h) belongs to some of them. */
enum class RenderCommand : unsigned int
{
  Render = 1u,
  Bench = 2u,
  Pick = 4u,
  View = 8u
};

/** Defaults derived from the data (documented in `depvr render --help` and docs/conventions.md):
 * percentiles of the volume's finite non-zero voxels. */
constexpr double kRefOpacityLowPercentile = 10.0;
constexpr double kRefOpacityHighPercentile = 50.0;
constexpr double kRefOpacityDefault = 0.6; // per mm at and above the high percentile
constexpr double kDepSigmoidOffsetPercentile = 75.0;
constexpr double kDepSigmoidMaxDefault = 0.3; // per mm
constexpr double kColorLowPercentile = 1.0;
constexpr double kColorHighPercentile = 99.0;
/** Step bounds, mm: below a tenth of a micron or above a kilometre a step is a typo (and a
 * step of 1e-300 would overflow the sample count); rays of more samples are refused too. */
constexpr double kMinimumStepMm = 1e-4;
constexpr double kMaximumStepMm = 1e6;
constexpr double kMaximumSamplesPerRay = 1e8;
/** Default half length of the 3D cursor lines, as a fraction of the picture's width. */
constexpr double kCursorLengthFraction = 0.08;

/** \class RenderDescription
 * \brief A render as a user states it: every option of `depvr render`, `bench` and `pick`, in
 * the text and units the command line takes (lengths mm, angles degrees, LPS coordinates,
 * opacities per mm, transfer-function values in the volume's units).
 *
 * The members' initial values are the defaults; the option table (RenderOptionTable) names each
 * member, its help and the commands it belongs to, so the command line, the `--scene` keys and
 * docs/cli.md come from one place. ValidateRenderDescription (depvrRenderScene.h) checks it with
 * the command line's error messages; PrepareRender and RunPreparedRender turn it into pictures.
 * A front end that holds the volumes in memory (Python, a viewer) sets ReferenceImage,
 * DependentImage and TransformObject instead of the paths.
 * \sa RenderOptionTable, PrepareRender, RunPreparedRender, ToSceneJson
 */
struct RenderDescription
{
  // Inputs and outputs.
  std::string Reference, Dependent, Output, Transform;
  std::string Pixel; // pick: "U,V"
  // Picture and camera.
  std::string Mode = "fused", Fusion = "hsv", View = "anterior", Size = "512x512", Shading = "on";
  std::string Weights = "0.5,0.5", Background = "0,0,0", DepthLimit = "single-pass", Skipping = "on",
              Vectorize = "on";
  double Saturation = 1.0, Azimuth = 0.0, Elevation = 0.0, Zoom = 1.0;
  double Step = DependentRenderingImageFilter::kStepDefaultMm;
  double Threshold = DependentRenderingImageFilter::kTerminationOpacityDefault;
  double Tolerance = 0.0; // grey levels; 0: off (the step as given)
  double Ambient = 0.2, Diffuse = 0.7, Specular = 0.3, Exponent = 20.0;
  // Transfer functions.
  std::string RefOpacity, RefColor, RefMaterials, DepOpacity, DepColor, DepSigmoid;
  double DepSigmoidMax = kDepSigmoidMaxDefault;
  std::string OutReference, OutDependent, OutDepth, OutTermination, Scene;
  unsigned int Threads = 0;
  bool Progress = false;
  // Reading and preprocessing.
  uint64_t ReferenceFrame = 0, DependentFrame = 0;
  std::string ReferenceSeries, DependentSeries, MemoryLimit = "8G";
  double GradientWeight = 0.0, GradientSigma = GradientWeightingImageFilter::kSigmaDefaultMm;
  std::string RefWindow, RefWindowMode = "clamp", DepWindow, DepWindowMode = "clamp";
  // Exploration.
  std::string ClipBox, CutBox, SearchDepth, DepComposite = "over", Cursor;
  std::vector<std::string> ClipPlanes;
  double CursorLength = 0.0;
  bool WithSlices = false;
  std::string Display = "radiological";
  // The options given explicitly (long names; AddRenderOptions fills it from the command line and
  // the scene): an explicit --step wins over --tolerance. A front end that sets members directly
  // adds the names it set.
  std::set<std::string> Given;
  // Volumes held in memory (not options): used instead of reading Reference, Dependent and
  // Transform when set; the paths then only name them in the sidecar.
  VolumeType::ConstPointer ReferenceImage, DependentImage;
  AffineTransformType::ConstPointer TransformObject;
};

} // namespace depvr

#endif
