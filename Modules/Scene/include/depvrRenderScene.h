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
/** The clock of the render's timings. */
using SceneClock = std::chrono::steady_clock;

/** \brief Milliseconds since t.
 * \ingroup depvrScene */
inline double
MillisecondsSince(SceneClock::time_point t)
{
  return std::chrono::duration<double, std::milli>(SceneClock::now() - t).count();
}

/** \brief What a command adds to the checks of the render description (bench: its own options).
 * \ingroup depvrScene */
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
 * \ingroup depvrScene
 * \sa RenderDescription, PrepareRender, RunPreparedRender */
struct RenderPlan
{
  // ValidateRenderDescription.
  /** The parsed --mode (default Fused). */
  DependentRenderingEnums::Mode Mode{ DependentRenderingEnums::Mode::Fused };
  /** The parsed --depth-limit (default SinglePass). */
  DependentRenderingEnums::DepthLimit DepthLimit{ DependentRenderingEnums::DepthLimit::SinglePass };
  /** The parsed --view (default Anterior). */
  CameraEnums::View View{ CameraEnums::View::Anterior };
  /** The parsed --dep-composite, or the comparison compositing of --mode (default Over). */
  DependentRenderingEnums::DependentCompositing Compositing{
    DependentRenderingEnums::DependentCompositing::Over
  };
  /** The parsed --pan, LPS mm (default none). */
  Vector3d Pan{ { 0, 0, 0 } };
  /** The parsed --cursor, LPS mm; empty: none. */
  std::vector<double> Cursor; // LPS mm; empty: none
  /** The clip box, LPS mm, narrowed by the clip planes (default all of space). */
  DependentRenderingImageFilter::BoxType ClipBox{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL,
                                                    HUGE_VAL } };
  /** The cut box, LPS mm (default none: X0 > X1). */
  DependentRenderingImageFilter::BoxType CutBox{ { 1, 0, 1, 0, 1, 0 } };
  /** The surface search depth, mm (default infinite: off). */
  double SearchDepth = HUGE_VAL;
  /** pick's --pixel: column, row. */
  std::vector<double> PickPixel;
  /** The parsed --size, pixels. */
  itk::Size<2> PictureSize;
  /** The parsed --weights: WR, WD. */
  std::vector<double> Weights;
  /** The parsed --background: R, G, B in [0,1]. */
  std::vector<double> Background;
  /** The same as the fusion filters' background colour (linear RGB). */
  std::array<double, 3> BackgroundColor{ { 0.0, 0.0, 0.0 } };
  /** The parsed --dep-sigmoid: offset, slope; empty: from the data. */
  std::vector<double> Sigmoid;
  /** \var RenderPlan::DependentRead
   * How the dependent is read (frame, series, memory limit). */
  /** How the reference is read (frame, series, memory limit). */
  ReadOptions ReferenceRead, DependentRead;
  /** \var RenderPlan::DepWindow
   * The parsed --dep-window: LOW, HIGH in the dependent's units; empty: none. */
  /** The parsed --ref-window: LOW, HIGH in the reference's units; empty: none. */
  std::vector<double> RefWindow, DepWindow;
  /** The parsed --ref-window-mode (default Clamp). */
  WindowLevelEnums::Mode RefWindowMode{ WindowLevelEnums::Mode::Clamp };
  /** The parsed --dep-window-mode (default Clamp). */
  WindowLevelEnums::Mode DepWindowMode{ WindowLevelEnums::Mode::Clamp };
  /** Whether the mode needs the dependent volume (all but reference mode). */
  bool NeedDependent = true;
  /** Whether ConfigureRenderer let --tolerance choose the step and floors. */
  bool ToleranceApplied = false; // ConfigureRenderer: --tolerance chose the step and floors
  /** How --tolerance chose the step (for the sidecar). */
  nlohmann::json ToleranceJson;   // how it chose the step (the sidecar's)
  /** The Phong coefficients of --ambient, --diffuse, --specular, --exponent. */
  PhongParameters Phong;
  /** \var RenderPlan::DepOpacity
   * The parsed --dep-opacity; empty: the sigmoid. */
  /** The parsed --ref-opacity; empty: from the data. */
  std::vector<PiecewiseLinearTransferFunction::OpacityPoint> RefOpacity, DepOpacity;
  /** \var RenderPlan::DepColor
   * The parsed --dep-color; empty: from the data. */
  /** The parsed --ref-color; empty: from the data. */
  std::vector<PiecewiseLinearTransferFunction::ColorPoint> RefColor, DepColor;
  /** The parsed --ref-materials; null: none. */
  MaterialTransferFunction::Pointer Materials;
  /** The output files: option, path. */
  std::vector<std::pair<std::string, std::string>> Outputs; // option, path
  // ReadRenderInputs.
  /** The worker threads used (--threads, 0 resolved to the cores). */
  unsigned int Threads = 1;
  /** When reading began. */
  SceneClock::time_point StartRead;
  /** \var RenderPlan::Dependent
   * The dependent volume, read and preprocessed. */
  /** The reference volume, read and preprocessed. */
  VolumeType::Pointer Reference, Dependent;
  /** Reference point -> dependent point; null: identity. */
  AffineTransformType::ConstPointer Transform;
  /** Milliseconds spent reading and preprocessing. */
  double ReadMs = 0.0;
  // BuildTransferFunctions.
  /** \var RenderPlan::DepFunction
   * The dependent's transfer function. */
  /** The reference's transfer function. */
  TransferFunction::Pointer RefFunction, DepFunction;
  /** The transfer functions as the sidecar describes them. */
  nlohmann::json TransferFunctionJson;
  // ConfigureRenderer.
  /** The camera of the description. */
  Camera::Pointer RenderCamera;
  /** The configured renderer (not yet run). */
  DependentRenderingImageFilter::Pointer Renderer;
};

/** \brief Every option checked and parsed, and every output path checked, before any file is read.
 * Throws UserError("--option", why) with the command line's messages.
 * \ingroup depvrScene */
void
ValidateRenderDescription(const RenderDescription & d, RenderCommand command, RenderPlan & plan,
                          const RenderCommandChecks & checks = {});

/** \brief Sets the threads, reads the volumes and the transform (or takes those held in memory),
 * preprocesses the reference and the dependent (window, gradient weighting), and checks the
 * samples per ray.
 * \ingroup depvrScene */
void
ReadRenderInputs(const RenderDescription & d, RenderPlan & plan);

/** \brief The user's transfer functions, or defaults from the data; and their description for the sidecar.
 * \ingroup depvrScene */
void
BuildTransferFunctions(const RenderDescription & d, RenderPlan & plan);

/** \brief The camera and the renderer of the description (not yet run).
 * \ingroup depvrScene */
void
ConfigureRenderer(const RenderDescription & d, RenderPlan & plan);

/** \brief ValidateRenderDescription, ReadRenderInputs, BuildTransferFunctions and ConfigureRenderer.
 * \code
 * depvr::RenderDescription d;
 * d.Reference = "mri.nii.gz";
 * d.Dependent = "pet.nii.gz";
 * d.Output = "fused.png";
 * depvr::RenderPlan plan = depvr::PrepareRender(d, depvr::RenderCommand::Render);
 * depvr::RenderResult result = depvr::RunPreparedRender(d, plan);
 * depvr::WriteRenderResult(d, plan, result, depvr::SceneClock::now());
 * \endcode
 * \ingroup depvrScene */
RenderPlan
PrepareRender(const RenderDescription & d, RenderCommand command, const RenderCommandChecks & checks = {});

/** \brief The picture of the mode from the two intermediate images: also what the bench compares.
 * \ingroup depvrScene */
RGBImageType::Pointer
MakePicture(const RenderDescription & d, const RenderPlan & plan, const RGBAImageType * referenceImage,
            const RGBAImageType * dependentImage);

/** \class RenderResult
 * \brief What a render gives: the picture as written (8-bit RGB, with the cursor and the slices
 * beside it when asked for), the intermediate images (premultiplied linear RGBA), the
 * termination depth (mm) and points (LPS mm; NaN where a ray has none), and the sidecar (the
 * JSON written beside the picture, without its "outputs", "picture" and "picture_kind").
 * \ingroup depvrScene
 * \sa RunPreparedRender, WriteRenderResult */
struct RenderResult
{
  /** The picture as written: 8-bit RGB. */
  PictureType::Pointer Picture;
  /** \var RenderResult::Dependent
   * The dependent intermediate image, premultiplied linear RGBA. */
  /** The reference intermediate image, premultiplied linear RGBA. */
  RGBAImageType::Pointer Reference, Dependent;
  /** The termination depth, mm from the entry into the reference domain; NaN where none. */
  FloatImageType::Pointer Depth;
  /** The termination points, LPS mm; NaN where none. */
  PointImageType::Pointer Termination;
  /** The sidecar JSON (without "outputs", "picture" and "picture_kind"). */
  nlohmann::json Sidecar;
};

/** \brief Runs the prepared renderer and makes the picture of the mode, the cursor and the slices.
 * \ingroup depvrScene */
RenderResult
RunPreparedRender(const RenderDescription & d, RenderPlan & plan);

/** \brief Writes the picture, the requested intermediate images and maps, and the sidecars, all or none
 * (temporary names, then renamed); the sidecar gets the write and total times (start: when the command began).
 * \ingroup depvrScene */
void
WriteRenderResult(const RenderDescription & d, const RenderPlan & plan, RenderResult & result,
                  SceneClock::time_point start);

// --- Option parsers (depvrRenderOptionParsing.cxx); each throws UserError naming its option ---

/** \brief "X0,X1,Y0,Y1,Z0,Z1" in LPS mm, each low bound at most its high bound; throws UserError(option).
 * \ingroup depvrScene */
DependentRenderingImageFilter::BoxType
BoxOption(const std::string & text, const char * option);

/** \brief "x>MM", "y<MM", ... (LPS, mm; "cursor" for the cursor's coordinate): keeps the side where the
 * inequality holds, by narrowing the clip box. Throws UserError.
 * \ingroup depvrScene */
void
ClipPlaneOption(const std::string & text, const std::vector<double> & cursor,
                DependentRenderingImageFilter::BoxType & box);

/** \brief "v:a,..." opacity points (opacity per mm, v in the volume's units); throws UserError(option).
 * \ingroup depvrScene */
std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
OpacityOption(const std::string & text, const char * option);

/** \brief "v:r:g:b,..." colour points (components in [0,1]); throws UserError(option).
 * \ingroup depvrScene */
std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ColorOption(const std::string & text, const char * option);

/** \brief "c:w:a:r:g:b,..." materials (centre, width, opacity per mm, diffuse colour); the Phong coefficients
 * scale the colours. Throws UserError.
 * \ingroup depvrScene */
MaterialTransferFunction::Pointer
MaterialsOption(const std::string & text, const PhongParameters & phong);

/** \brief "WxH" in pixels, each from 1 to 16384; throws UserError.
 * \ingroup depvrScene */
itk::Size<2>
ParseSize(const std::string & text);

// --- JSON of the sidecars and of pick (depvrRenderJson.cxx) ---

/** \brief The volume's path, size, spacing (mm), origin (LPS mm) and direction as JSON (the sidecar's).
 * \ingroup depvrScene */
nlohmann::json
GeometryJson(const VolumeType * image, const std::string & path);

/** \brief The sidecar of a picture: its name with .json for its extension.
 * \ingroup depvrScene */
std::string
SidecarPath(const std::string & picture);

/** \brief What the ray of pixel (u, v) met, with the volumes' values at its termination point (pick's JSON).
 * \ingroup depvrScene */
nlohmann::json
PickJson(const DependentRenderingImageFilter::PickResult & r, unsigned int u, unsigned int v,
         const VolumeType * reference, const VolumeType * dependent, const AffineTransformType * transform);

} // namespace depvr

#endif
