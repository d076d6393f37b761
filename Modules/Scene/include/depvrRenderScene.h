#ifndef depvrRenderScene_h
#define depvrRenderScene_h

// A render description run: checked (ValidateRenderDescription, the command line's errors word for
// word and in its order), prepared (the volumes read and preprocessed, the transfer functions from
// the options or the data, the camera and the renderer configured), rendered (the picture of the
// mode, the intermediate images, the termination maps, the sidecar), and written. The command
// line's render, bench and pick, and every other front end, run these.

#include "depvrDependentRenderingImageFilter.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrRenderDescription.h"
#include "depvrVolumeIO.h"
#include "depvrWindowLevelImageFilter.h"
#include "nlohmann/json.hpp"
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace depvr
{
using SceneClock = std::chrono::steady_clock;

/** Milliseconds since t. */
inline double
MillisecondsSince(SceneClock::time_point t)
{
  return std::chrono::duration<double, std::milli>(SceneClock::now() - t).count();
}

/** What a command adds to the checks of the render description (bench: its own options). */
struct RenderCommandChecks
{
  /** Non-empty: the option that needs the plain optical model (bench's "--accuracy"): cutting,
   * the search depth and the comparison compositings are refused with it. */
  std::string GroundTruthOption;
  /** Checks the command's own options where the outputs are checked and returns its output
   * files (option, path; they get no sidecar). */
  std::function<std::vector<std::pair<std::string, std::string>>()> CheckOptions;
  /** A front end that keeps the picture in memory (Python's render, whose Result.save writes it
   * later): an empty --output of `render` is then no error. */
  bool OutputOptional = false;
};

/** \class RenderPlan
 * \brief A render description checked and turned into what runs: each stage of PrepareRender
 * fills its part (ValidateRenderDescription the parsed options, ReadRenderInputs the volumes,
 * BuildTransferFunctions the transfer functions, ConfigureRenderer the camera and the filter).
 * \sa RenderDescription, PrepareRender, RunPreparedRender */
struct RenderPlan
{
  // ValidateRenderDescription.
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
  bool ToleranceApplied = false; // ConfigureRenderer: --tolerance chose the step and floors
  nlohmann::json ToleranceJson;   // how it chose the step (the sidecar's)
  PhongParameters Phong;
  std::vector<PiecewiseLinearTransferFunction::OpacityPoint> RefOpacity, DepOpacity;
  std::vector<PiecewiseLinearTransferFunction::ColorPoint> RefColor, DepColor;
  MaterialTransferFunction::Pointer Materials;
  std::vector<std::pair<std::string, std::string>> Outputs; // option, path
  // ReadRenderInputs.
  unsigned int Threads = 1;
  SceneClock::time_point StartRead;
  VolumeType::Pointer Reference, Dependent;
  AffineTransformType::ConstPointer Transform;
  double ReadMs = 0.0;
  // BuildTransferFunctions.
  TransferFunction::Pointer RefFunction, DepFunction;
  nlohmann::json TransferFunctionJson;
  // ConfigureRenderer.
  Camera::Pointer RenderCamera;
  DependentRenderingImageFilter::Pointer Renderer;
};

/** Every option checked and parsed, and every output path checked, before any file is read.
 * Throws UserError("--option", why) with the command line's messages. */
void
ValidateRenderDescription(const RenderDescription & d, RenderCommand command, RenderPlan & plan,
                          const RenderCommandChecks & checks = {});

/** Sets the threads, reads the volumes and the transform (or takes those held in memory),
 * preprocesses the reference and the dependent (window, gradient weighting), and checks the
 * samples per ray. */
void
ReadRenderInputs(const RenderDescription & d, RenderPlan & plan);

/** The user's transfer functions, or defaults from the data; and their description for the sidecar. */
void
BuildTransferFunctions(const RenderDescription & d, RenderPlan & plan);

/** The camera and the renderer of the description (not yet run). */
void
ConfigureRenderer(const RenderDescription & d, RenderPlan & plan);

/** ValidateRenderDescription, ReadRenderInputs, BuildTransferFunctions and ConfigureRenderer. */
RenderPlan
PrepareRender(const RenderDescription & d, RenderCommand command, const RenderCommandChecks & checks = {});

/** The picture of the mode from the two intermediate images: also what the bench compares. */
RGBImageType::Pointer
MakePicture(const RenderDescription & d, const RenderPlan & plan, const RGBAImageType * referenceImage,
            const RGBAImageType * dependentImage);

/** \class RenderResult
 * \brief What a render gives: the picture as written (8-bit RGB, with the cursor and the slices
 * beside it when asked for), the intermediate images (premultiplied linear RGBA), the
 * termination depth (mm) and points (LPS mm; NaN where a ray has none), and the sidecar (the
 * JSON written beside the picture, without its "outputs", "picture" and "picture_kind").
 * \sa RunPreparedRender, WriteRenderResult */
struct RenderResult
{
  PictureType::Pointer Picture;
  RGBAImageType::Pointer Reference, Dependent;
  FloatImageType::Pointer Depth;
  PointImageType::Pointer Termination;
  nlohmann::json Sidecar;
};

/** Runs the prepared renderer and makes the picture of the mode, the cursor and the slices. */
RenderResult
RunPreparedRender(const RenderDescription & d, RenderPlan & plan);

/** Writes the picture, the requested intermediate images and maps, and the sidecars, all or none
 * (temporary names, then renamed); the sidecar gets the write and total times. */
void
WriteRenderResult(const RenderDescription & d, const RenderPlan & plan, RenderResult & result,
                  SceneClock::time_point start);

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

nlohmann::json
GeometryJson(const VolumeType * image, const std::string & path);

/** The sidecar of a picture: its name with .json for its extension. */
std::string
SidecarPath(const std::string & picture);

/** What the ray of pixel (u, v) met, with the volumes' values at its termination point. */
nlohmann::json
PickJson(const DependentRenderingImageFilter::PickResult & r, unsigned int u, unsigned int v,
         const VolumeType * reference, const VolumeType * dependent, const AffineTransformType * transform);

} // namespace depvr

#endif
