// depvr render, bench and pick: every option is checked before any file is read or written
// (depvrRenderScene.h). The order of the checks is the order of the errors a user sees.
#include "depvrRenderScene.h"

#include "depvrCommandLineParsing.h"
#include "depvrToleranceSettings.h"
#include <sstream>
#include <stdexcept>

namespace depvr
{
using Json = nlohmann::json;
namespace
{
/** --dep-composite and --mode (intermix, mip and average are dependent renderings). */
void
CheckModes(const RenderDescription & o, RenderPlan & plan)
{
  try
  {
    plan.Compositing = DependentCompositingFromString(o.DepComposite);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--dep-composite", e.what());
  }
  if (o.Mode == "intermix" || o.Mode == "mip" || o.Mode == "average")
  {
    if (plan.Compositing != DependentRenderingEnums::DependentCompositing::Over)
    {
      throw UserError("--dep-composite", "cannot be combined with --mode " + o.Mode);
    }
    plan.Compositing = DependentCompositingFromString(o.Mode);
    plan.Mode = DependentRenderingEnums::Mode::Dependent;
  }
  else
  {
    try
    {
      plan.Mode = ModeFromString(o.Mode);
    }
    catch (const std::invalid_argument & e)
    {
      throw UserError("--mode", std::string(e.what()).substr(0, std::string(e.what()).size() - 1) +
                                  ", intermix, mip or average)");
    }
  }
}

/** The cursor, the slices, cutting, the search depth and the picked pixel. */
void
CheckExploration(const RenderDescription & o, RenderCommand command, const RenderCommandChecks & checks,
                 RenderPlan & plan)
{
  if (!o.Pan.empty())
  {
    const std::vector<double> pan = ParseNumberList(o.Pan, 3, "--pan");
    for (int a = 0; a < 3; ++a)
    {
      if (!(std::abs(pan[a]) <= 1e6))
        throw UserError("--pan", "coordinates must be within 1e6 mm");
      plan.Pan[a] = pan[a];
    }
  }
  if (!o.Cursor.empty())
  {
    plan.Cursor = ParseNumberList(o.Cursor, 3, "--cursor");
    for (double c : plan.Cursor)
      if (std::abs(c) > 1e6)
        throw UserError("--cursor", "coordinates must be within 1e6 mm");
  }
  if (!(o.CursorLength >= 0.0) || !std::isfinite(o.CursorLength))
  {
    throw UserError("--cursor-length", "must be a non-negative number of mm");
  }
  if (o.Display != "radiological" && o.Display != "neurological")
  {
    throw UserError("--display", "'" + o.Display + "' (expected radiological or neurological)");
  }
  if (o.WithSlices && o.Dependent.empty() && !o.DependentImage)
  {
    throw UserError("--with-slices", "needs a dependent volume");
  }
  if (!o.ClipBox.empty())
  {
    plan.ClipBox = BoxOption(o.ClipBox, "--clip-box");
  }
  for (const std::string & plane : o.ClipPlanes)
  {
    ClipPlaneOption(plane, plan.Cursor, plan.ClipBox);
  }
  if (!o.CutBox.empty())
  {
    plan.CutBox = BoxOption(o.CutBox, "--cut-box");
  }
  if (!checks.GroundTruthOption.empty() &&
      (!o.ClipBox.empty() || !o.CutBox.empty() || !o.ClipPlanes.empty() || !o.SearchDepth.empty() ||
       plan.Compositing != DependentRenderingEnums::DependentCompositing::Over))
  {
    // The ground truth renderer implements the optical model of DESIGN.md only.
    throw UserError(checks.GroundTruthOption, "cannot be combined with cutting, --search-depth or comparison modes");
  }
  if (!o.SearchDepth.empty())
  {
    plan.SearchDepth = ParseNumberList(o.SearchDepth, 1, "--search-depth")[0];
    if (!(plan.SearchDepth >= 0.0))
    {
      throw UserError("--search-depth", "must be a non-negative number of mm");
    }
  }
  if (command == RenderCommand::Pick)
  {
    plan.PickPixel = ParseNumberList(o.Pixel, 2, "--pixel");
    for (double x : plan.PickPixel)
    {
      if (!(x >= 0.0) || std::floor(x) != x)
      {
        throw UserError("--pixel", "'" + o.Pixel + "': U and V must be whole numbers from 0");
      }
    }
  }
}

/** The traversal, the camera, the shading, the picture's size and background. */
void
CheckRendering(const RenderDescription & o, RenderCommand command, RenderPlan & plan)
{
  try
  {
    plan.DepthLimit = DepthLimitFromString(o.DepthLimit);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--depth-limit", e.what());
  }
  try
  {
    plan.View = ViewFromString(o.View);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--view", e.what());
  }
  if (o.Fusion != "hsv" && o.Fusion != "weighted" && o.Fusion != "perceptual")
  {
    throw UserError("--fusion", "unknown fusion '" + o.Fusion + "' (expected hsv, weighted or perceptual)");
  }
  CheckThreadCount(o.Threads);
  if (o.Shading != "on" && o.Shading != "off")
  {
    throw UserError("--shading", "'" + o.Shading + "' (expected on or off)");
  }
  if (o.Skipping != "on" && o.Skipping != "off")
  {
    throw UserError("--skipping", "'" + o.Skipping + "' (expected on or off)");
  }
  if (o.Vectorize != "on" && o.Vectorize != "off")
  {
    throw UserError("--vectorize", "'" + o.Vectorize + "' (expected on or off)");
  }
  if (!(o.Step > 0.0) || !std::isfinite(o.Step))
  {
    throw UserError("--step", "must be a positive number of mm");
  }
  if (o.Step < kMinimumStepMm || o.Step > kMaximumStepMm)
  {
    std::ostringstream msg;
    msg << "must be from " << kMinimumStepMm << " to " << kMaximumStepMm << " mm";
    throw UserError("--step", msg.str());
  }
  if (!(o.Threshold > 0.0 && o.Threshold <= 1.0))
  {
    throw UserError("--threshold", "must be in (0, 1]");
  }
  if ((o.Tolerance != 0.0 || o.Given.count("tolerance")) &&
      !(std::isfinite(o.Tolerance) && o.Tolerance > 0.0 && o.Tolerance <= kMaximumTolerance))
  {
    std::ostringstream msg;
    msg << "must be a number of grey levels > 0 and <= " << kMaximumTolerance;
    throw UserError("--tolerance", msg.str());
  }
  if (!(o.Saturation >= 0.0 && o.Saturation <= 1.0))
  {
    throw UserError("--saturation", "must be in [0, 1]");
  }
  if (!(o.Zoom >= 1e-6 && o.Zoom <= 1e6))
  {
    // Beyond these the pixel spacing underflows the image's direction matrix (ITK: singular).
    throw UserError("--zoom", "must be a number from 1e-6 to 1e6");
  }
  if (!std::isfinite(o.Azimuth) || !std::isfinite(o.Elevation))
  {
    throw UserError("--azimuth/--elevation", "must be finite numbers of degrees");
  }
  if (!(o.DepSigmoidMax >= 0.0 && o.DepSigmoidMax <= 1.0))
  {
    throw UserError("--dep-sigmoid-max", "must be in [0, 1]");
  }
  for (double x : { o.Ambient, o.Diffuse, o.Specular })
  {
    if (!(x >= 0.0) || !std::isfinite(x))
    {
      throw UserError("--ambient/--diffuse/--specular", "must be non-negative numbers");
    }
  }
  if (!(o.Exponent >= 0.0) || !std::isfinite(o.Exponent))
  {
    throw UserError("--exponent", "must be a non-negative number");
  }
  plan.PictureSize = ParseSize(o.Size);
  if (command == RenderCommand::Pick && (plan.PickPixel[0] >= plan.PictureSize[0] || plan.PickPixel[1] >= plan.PictureSize[1]))
  {
    throw UserError("--pixel", "'" + o.Pixel + "' is outside the " + o.Size + " picture");
  }
  plan.Weights = ParseNumberList(o.Weights, 2, "--weights");
  if (plan.Weights[0] < 0.0 || plan.Weights[1] < 0.0)
  {
    throw UserError("--weights", "weights must be non-negative");
  }
  plan.Background = ParseNumberList(o.Background, 3, "--background");
  for (double b : plan.Background)
  {
    if (b < 0.0 || b > 1.0)
    {
      throw UserError("--background", "components must be in [0, 1]");
    }
  }
  plan.BackgroundColor = { { plan.Background[0], plan.Background[1], plan.Background[2] } };
}

/** The transfer functions, the reading and the preprocessing of the volumes. */
void
CheckTransferFunctionsAndInputs(const RenderDescription & o, RenderPlan & plan)
{
  if (!o.RefMaterials.empty() && !o.RefColor.empty())
  {
    throw UserError("--ref-materials", "cannot be combined with --ref-color (each material has its colour)");
  }
  if (!o.RefMaterials.empty() && !o.RefOpacity.empty())
  {
    throw UserError("--ref-materials", "cannot be combined with --ref-opacity");
  }
  if (!o.DepOpacity.empty() && !o.DepSigmoid.empty())
  {
    throw UserError("--dep-opacity", "cannot be combined with --dep-sigmoid");
  }
  if (!o.DepSigmoid.empty())
  {
    plan.Sigmoid = ParseNumberList(o.DepSigmoid, 2, "--dep-sigmoid");
  }
  plan.ReferenceRead.MemoryLimitBytes = plan.DependentRead.MemoryLimitBytes =
    ParseMemorySize(o.MemoryLimit, "--memory-limit");
  plan.ReferenceRead.Frame = o.ReferenceFrame;
  plan.DependentRead.Frame = o.DependentFrame;
  plan.ReferenceRead.Series = o.ReferenceSeries;
  plan.DependentRead.Series = o.DependentSeries;
  if (!(o.GradientWeight >= 0.0 && o.GradientWeight <= 1.0))
  {
    throw UserError("--gradient-weight", "must be in [0, 1]");
  }
  if (!(o.GradientSigma >= 0.0) || !std::isfinite(o.GradientSigma))
  {
    throw UserError("--gradient-sigma", "must be a non-negative number of mm");
  }
  try
  {
    plan.RefWindowMode = WindowLevelModeFromString(o.RefWindowMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--ref-window-mode", e.what());
  }
  try
  {
    plan.DepWindowMode = WindowLevelModeFromString(o.DepWindowMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--dep-window-mode", e.what());
  }
  if (!o.RefWindow.empty())
  {
    plan.RefWindow = ParseNumberList(o.RefWindow, 2, "--ref-window");
    if (!(plan.RefWindow[1] > plan.RefWindow[0]))
      throw UserError("--ref-window", "LOW must be below HIGH");
  }
  if (!o.DepWindow.empty())
  {
    plan.DepWindow = ParseNumberList(o.DepWindow, 2, "--dep-window");
    if (!(plan.DepWindow[1] > plan.DepWindow[0]))
      throw UserError("--dep-window", "LOW must be below HIGH");
  }
  plan.NeedDependent = plan.Mode != DependentRenderingEnums::Mode::Reference;
  if (plan.NeedDependent && o.Dependent.empty() && !o.DependentImage)
  {
    throw UserError("--dependent", "mode " + o.Mode + " needs a dependent volume");
  }
  plan.Phong.Ambient = o.Ambient;
  plan.Phong.Diffuse = o.Diffuse;
  plan.Phong.Specular = o.Specular;
  plan.Phong.Exponent = o.Exponent;
  // Parse transfer-function texts now, so their errors come before the inputs are read.
  if (!o.RefOpacity.empty())
    plan.RefOpacity = OpacityOption(o.RefOpacity, "--ref-opacity");
  if (!o.RefColor.empty())
    plan.RefColor = ColorOption(o.RefColor, "--ref-color");
  if (!o.DepOpacity.empty())
    plan.DepOpacity = OpacityOption(o.DepOpacity, "--dep-opacity");
  if (!o.DepColor.empty())
    plan.DepColor = ColorOption(o.DepColor, "--dep-color");
  if (!o.RefMaterials.empty())
    plan.Materials = MaterialsOption(o.RefMaterials, plan.Phong);
}

/** The output paths: extensions, directories, and no output over an input or another output. */
void
CheckOutputs(const RenderDescription & o, RenderCommand command, const RenderCommandChecks & checks,
             RenderPlan & plan)
{
  if (checks.CheckOptions)
  {
    for (const auto & out : checks.CheckOptions())
    {
      if (!out.second.empty())
        plan.Outputs.push_back(out);
    }
  }
  if (command == RenderCommand::Render && !(checks.OutputOptional && o.Output.empty()))
  {
    CheckOutputPath(o.Output, "--output", true, false);
    plan.Outputs.emplace_back("--output", o.Output);
  }
  if (!o.OutReference.empty())
  {
    CheckOutputPath(o.OutReference, "--output-reference", true, true);
    if (IsNiftiPath(o.OutReference))
      // Float RGBA has no NIfTI type: ITK wrote RGBA32 (four bytes) with float data.
      throw UserError("--output-reference", "'" + o.OutReference + "': float RGBA is written as .png, .nrrd or .mha (NIfTI has no such type)");
    plan.Outputs.emplace_back("--output-reference", o.OutReference);
  }
  if (!o.OutDependent.empty())
  {
    if (plan.Mode == DependentRenderingEnums::Mode::Reference)
      // It would be written blank and labelled as a dependent image.
      throw UserError("--output-dependent", "--mode reference makes no dependent image");
    CheckOutputPath(o.OutDependent, "--output-dependent", true, true);
    if (IsNiftiPath(o.OutDependent))
      // Float RGBA has no NIfTI type: ITK wrote RGBA32 (four bytes) with float data.
      throw UserError("--output-dependent", "'" + o.OutDependent + "': float RGBA is written as .png, .nrrd or .mha (NIfTI has no such type)");
    plan.Outputs.emplace_back("--output-dependent", o.OutDependent);
  }
  if (!o.OutDepth.empty())
  {
    CheckOutputPath(o.OutDepth, "--output-depth", false, true);
    plan.Outputs.emplace_back("--output-depth", o.OutDepth);
  }
  if (!o.OutTermination.empty())
  {
    CheckOutputPath(o.OutTermination, "--output-termination", false, true);
    plan.Outputs.emplace_back("--output-termination", o.OutTermination);
  }
  {
    std::vector<NamedOutput> files;
    for (const auto & out : plan.Outputs)
    {
      files.push_back({ out.first, out.second });
      const bool commandFile = out.first.rfind("--output", 0) != 0; // the command's own files have no sidecar
      if (IsPicturePath(out.second) && !commandFile)
        files.push_back({ out.first + " sidecar", SidecarPath(out.second) });
    }
    CheckDistinctOutputs(files, { o.Reference, o.Dependent, o.Transform, o.Scene });
  }
}
} // namespace

void
ValidateRenderDescription(const RenderDescription & o, RenderCommand command, RenderPlan & plan,
                          const RenderCommandChecks & checks)
{
  if (o.Reference.empty() && !o.ReferenceImage)
  {
    throw UserError("--reference", "a reference volume is required"); // the command line's CLI11 says so first
  }
  CheckModes(o, plan);
  CheckExploration(o, command, checks, plan);
  CheckRendering(o, command, plan);
  CheckTransferFunctionsAndInputs(o, plan);
  CheckOutputs(o, command, checks, plan);
}

} // namespace depvr
