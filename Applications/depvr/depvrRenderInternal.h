#ifndef depvrRenderInternal_h
#define depvrRenderInternal_h

// Private to the render command (depvr render, bench and pick share it): its options, the state
// its stages hand on, and their functions. The stages run in this order, each in its file:
//   depvrRenderCommand.cxx        RunRender, RunRenderOrBench, RunPick: the stages, then bench or pick
//   depvrRenderOptions.cxx        DeclareRenderOptions: the CLI11 options and their help
//   depvrRenderChecks.cxx         CheckRenderOptions: every option checked before any file is read
//   depvrRenderOptionParsing.cxx  the parsers of boxes, clip planes, transfer functions, materials, size
//   depvrRenderPipeline.cxx       ReadRenderInputs, BuildTransferFunctions, ConfigureRenderer, MakePicture
//   depvrRenderOutputs.cxx        RenderAndWrite: the render, the picture, its files and sidecars
//   depvrRenderJson.cxx           GeometryJson, PickJson, SidecarPath
//   depvrProgressPrinter.h        the "rendering NN%" observer

#include "depvrBench.h"
#include "depvrDependentRenderingImageFilter.h"
#include "depvrGradientWeightingImageFilter.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrVolumeIO.h"
#include "depvrWindowLevelImageFilter.h"
#include "nlohmann/json.hpp"
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace depvr
{
namespace render_detail
{
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

inline double
Since(Clock::time_point t)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/** Defaults derived from the data (documented in --help): percentiles of non-zero voxels. */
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

/** The options as given (CLI11 writes them here). */
struct RenderOptions
{
  std::string Reference, Dependent, Output, Transform;
  std::string Mode = "fused", Fusion = "hsv", View = "anterior", Size = "512x512", Shading = "on";
  std::string Weights = "0.5,0.5", Background = "0,0,0", DepthLimit = "single-pass", Skipping = "on",
              Vectorize = "on";
  double Saturation = 1.0, Azimuth = 0.0, Elevation = 0.0, Zoom = 1.0;
  double Step = DependentRenderingImageFilter::kStepDefaultMm;
  double Threshold = DependentRenderingImageFilter::kTerminationOpacityDefault;
  double Ambient = 0.2, Diffuse = 0.7, Specular = 0.3, Exponent = 20.0;
  std::string RefOpacity, RefColor, RefMaterials, DepOpacity, DepColor, DepSigmoid;
  double DepSigmoidMax = kDepSigmoidMaxDefault;
  std::string OutReference, OutDependent, OutDepth, OutTermination, Scene;
  unsigned int Threads = 0;
  bool Progress = false;
  // Reading and preprocessing (issue 3).
  uint64_t ReferenceFrame = 0, DependentFrame = 0;
  std::string ReferenceSeries, DependentSeries, MemoryLimit = "8G";
  double GradientWeight = 0.0, GradientSigma = GradientWeightingImageFilter::kSigmaDefaultMm;
  std::string RefWindow, RefWindowMode = "clamp", DepWindow, DepWindowMode = "clamp";
  // Exploration (issue 6).
  std::string ClipBox, CutBox, SearchDepth, DepComposite = "over", Cursor;
  std::vector<std::string> ClipPlanes;
  double CursorLength = 0.0;
  bool WithSlices = false;
  std::string Display = "radiological";
};

/** depvr pick: the pixel whose ray is traced. */
struct PickRequest
{
  std::string Pixel;
};

/** What one stage hands to the next: the options parsed and checked (CheckRenderOptions), the
 * volumes read (ReadRenderInputs), the transfer functions (BuildTransferFunctions) and the
 * configured renderer (ConfigureRenderer). */
struct RenderPlan
{
  // CheckRenderOptions.
  DependentRenderingEnums::Mode Mode{ DependentRenderingEnums::Mode::Fused };
  DependentRenderingEnums::DepthLimit DepthLimit{ DependentRenderingEnums::DepthLimit::SinglePass };
  CameraEnums::View View{ CameraEnums::View::Anterior };
  DependentRenderingEnums::DependentCompositing Compositing{
    DependentRenderingEnums::DependentCompositing::Over
  };
  std::vector<double> Cursor; // LPS mm; empty: none
  DependentRenderingImageFilter::BoxType ClipBox{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL,
                                                    HUGE_VAL } };
  DependentRenderingImageFilter::BoxType CutBox{ { 1, 0, 1, 0, 1, 0 } };
  double SearchDepth = HUGE_VAL;
  std::vector<double> PickPixel;
  itk::Size<2> PictureSize;
  std::vector<double> Weights;
  std::vector<double> Background;
  std::array<double, 3> BackgroundColor{ { 0.0, 0.0, 0.0 } };
  std::vector<double> Sigmoid;
  ReadOptions ReferenceRead, DependentRead;
  std::vector<double> RefWindow, DepWindow;
  WindowLevelEnums::Mode RefWindowMode{ WindowLevelEnums::Mode::Clamp };
  WindowLevelEnums::Mode DepWindowMode{ WindowLevelEnums::Mode::Clamp };
  bool NeedDependent = true;
  PhongParameters Phong;
  std::vector<PiecewiseLinearTransferFunction::OpacityPoint> RefOpacity, DepOpacity;
  std::vector<PiecewiseLinearTransferFunction::ColorPoint> RefColor, DepColor;
  MaterialTransferFunction::Pointer Materials;
  std::vector<std::pair<std::string, std::string>> Outputs; // option, path
  // ReadRenderInputs.
  unsigned int Threads = 1;
  Clock::time_point StartRead;
  VolumeType::Pointer Reference, Dependent;
  AffineTransformType::ConstPointer Transform;
  double ReadMs = 0.0;
  // BuildTransferFunctions.
  TransferFunction::Pointer RefFunction, DepFunction;
  Json TransferFunctionJson;
  // ConfigureRenderer.
  Camera::Pointer RenderCamera;
  DependentRenderingImageFilter::Pointer Renderer;
};

// --- The stages ---

/** The options of render (bench: with AddBenchOptions, no outputs; pick: --pixel, no outputs). */
void
DeclareRenderOptions(CLI::App & app, RenderOptions & o, BenchOptions * bench, PickRequest * pick);

/** Every option checked and parsed, and every output path checked, before any file is read.
 * Throws UserError. */
void
CheckRenderOptions(const RenderOptions & o, const BenchOptions * bench, const PickRequest * pick,
                   RenderPlan & plan);

/** Sets the threads, reads the volumes and the transform, preprocesses the reference and the
 * dependent (window, gradient weighting), and checks the samples per ray. */
void
ReadRenderInputs(const RenderOptions & o, RenderPlan & plan);

/** The user's transfer functions, or defaults from the data; and their description for the sidecar. */
void
BuildTransferFunctions(const RenderOptions & o, RenderPlan & plan);

/** The camera and the renderer of the options (not yet run). */
void
ConfigureRenderer(const RenderOptions & o, RenderPlan & plan);

/** The picture of the mode from the two intermediate images: also what the bench compares. */
RGBImageType::Pointer
MakePicture(const RenderOptions & o, const RenderPlan & plan, const RGBAImageType * referenceImage,
            const RGBAImageType * dependentImage);

/** depvr render: runs the renderer, makes the picture (cursor, slices) and writes it, the
 * requested intermediate images and the sidecars, all or none. */
int
RenderAndWrite(const RenderOptions & o, RenderPlan & plan, Clock::time_point startAll);

// --- Option parsers (depvrRenderOptionParsing.cxx); each throws UserError naming its option ---

/** "X0,X1,Y0,Y1,Z0,Z1" in LPS mm, each low bound at most its high bound. */
DependentRenderingImageFilter::BoxType
BoxOption(const std::string & text, const char * option);

/** "x>MM", "y<MM", ... (LPS, mm; "cursor" for the cursor's coordinate): keeps the side where the
 * inequality holds, by narrowing the clip box. */
void
ClipPlaneOption(const std::string & text, const std::vector<double> & cursor,
                DependentRenderingImageFilter::BoxType & box);

std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
OpacityOption(const std::string & text, const char * option);

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ColorOption(const std::string & text, const char * option);

/** "c:w:a:r:g:b,..." materials (centre, width, opacity per mm, diffuse colour). */
MaterialTransferFunction::Pointer
MaterialsOption(const std::string & text, const PhongParameters & phong);

/** "WxH", each from 1 to 16384. */
itk::Size<2>
ParseSize(const std::string & text);

// --- JSON of the sidecars and of pick (depvrRenderJson.cxx) ---

Json
GeometryJson(const VolumeType * image, const std::string & path);

/** The sidecar of a picture: its name with .json for its extension. */
std::string
SidecarPath(const std::string & picture);

/** What the ray of pixel (u, v) met, with the volumes' values at its termination point. */
Json
PickJson(const DependentRenderingImageFilter::PickResult & r, unsigned int u, unsigned int v,
         const VolumeType * reference, const VolumeType * dependent, const AffineTransformType * transform);

} // namespace render_detail
} // namespace depvr

#endif
