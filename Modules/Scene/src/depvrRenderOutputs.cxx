// A prepared render run (depvrRenderScene.h): the renderer, the picture of the mode with the
// cursor and the slices, the sidecar; then its files, all or none.
#include "depvrRenderScene.h"

#include "depvrCursorOverlay.h"
#include "depvrOrthoSlice.h"
#include "depvrPictures.h"
#include "depvrSlicePanel.h"

namespace depvr
{
namespace
{
using Json = nlohmann::json;

/** The sidecar: everything needed to reproduce and interpret the picture. */
Json
SidecarJson(const RenderDescription & o, const RenderPlan & plan, const CursorStyle & cursorStyle,
            const CursorPixels & cursorPixels)
{
  const auto & renderer = plan.Renderer;
  const CameraFrame & frame = renderer->GetCameraFrame();
  Json sidecar;
  sidecar["depvr_version"] = DEPVR_VERSION;
  sidecar["command"] = "render";
  sidecar["inputs"]["reference"] = GeometryJson(plan.Reference, o.Reference);
  if (plan.Dependent)
    sidecar["inputs"]["dependent"] = GeometryJson(plan.Dependent, o.Dependent);
  sidecar["inputs"]["transform"] = o.Transform.empty() ? Json(nullptr) : Json(o.Transform);
  sidecar["inputs"]["scene"] = o.Scene.empty() ? Json(nullptr) : Json(o.Scene);
  Json & p = sidecar["parameters"];
  p["mode"] = o.Mode;
  p["fusion"] = o.Fusion;
  p["saturation"] = o.Saturation;
  p["weights"] = plan.Weights;
  p["size"] = { plan.PictureSize[0], plan.PictureSize[1] };
  p["step_mm"] = renderer->GetStep(); // --tolerance's where it chose it
  p["threshold"] = o.Threshold;
  if (o.Tolerance > 0.0)
  {
    p["tolerance"] = { { "grey_levels", o.Tolerance },
                       { "applied", plan.ToleranceApplied },
                       { "reference_opacity_floor_per_mm", renderer->GetReferenceOpacityFloor() },
                       { "dependent_opacity_floor_per_mm", renderer->GetDependentOpacityFloor() } };
    if (plan.ToleranceApplied)
      p["tolerance"]["search"] = plan.ToleranceJson;
  }
  p["shading"] = o.Shading;
  p["phong"] = { { "ambient", o.Ambient }, { "diffuse", o.Diffuse }, { "specular", o.Specular },
                 { "exponent", o.Exponent } };
  p["background"] = plan.Background;
  p["threads"] = plan.Threads;
  p["depth_limit"] = o.DepthLimit;
  // What ran (the filter decides): --depth-limit is a request.
  p["traversal"] = plan.Mode == DependentRenderingEnums::Mode::Reference
                     ? "reference only"
                     : (renderer->GetUsedSinglePass() ? "single-pass" : "two-pass");
  p["skipping"] = o.Skipping;
  p["vectorize"] = o.Vectorize;
  p["vectorized"] = renderer->GetUsedVectorized(); // what ran (AVX2, and a traversal that batches)
  p["transfer_functions"] = plan.TransferFunctionJson;
  {
    auto bound = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
    Json clip = Json::array(), cut = Json::array();
    for (int a = 0; a < 6; ++a)
    {
      clip.push_back(bound(plan.ClipBox[a]));
      cut.push_back(plan.CutBox[a]);
    }
    p["clip_box_lps_mm"] = clip; // null: unbounded
    p["cut_box_lps_mm"] = o.CutBox.empty() ? Json(nullptr) : cut;
    p["search_depth_mm"] = o.SearchDepth.empty() ? Json(nullptr) : Json(plan.SearchDepth);
    p["dependent_compositing"] = ToString(plan.Compositing);
    if (!plan.Cursor.empty())
    {
      p["cursor"] = { { "lps_mm", plan.Cursor },
                      { "half_length_mm", cursorStyle.HalfLengthMm },
                      { "visible_pixels", cursorPixels.Visible },
                      { "hidden_pixels", cursorPixels.Hidden } };
    }
  }
  p["preprocessing"] = { { "gradient_weight", o.GradientWeight },
                         { "gradient_sigma_mm", o.GradientSigma },
                         { "ref_window", plan.RefWindow.empty() ? Json(nullptr) : Json(plan.RefWindow) },
                         { "ref_window_mode", o.RefWindowMode },
                         { "dep_window", plan.DepWindow.empty() ? Json(nullptr) : Json(plan.DepWindow) },
                         { "dep_window_mode", o.DepWindowMode },
                         { "reference_frame", o.ReferenceFrame },
                         { "dependent_frame", o.DependentFrame } };
  Json & cam = sidecar["camera"];
  cam["projection"] = "orthographic";
  cam["view"] = o.View;
  cam["azimuth_deg"] = o.Azimuth;
  cam["elevation_deg"] = o.Elevation;
  cam["zoom"] = o.Zoom;
  if (!o.Pan.empty())
    cam["pan_lps_mm"] = plan.Pan;
  cam["direction"] = frame.Direction;
  cam["up"] = frame.Up;
  cam["right"] = frame.Right;
  cam["center_lps_mm"] = frame.Center;
  cam["pixel_spacing_mm"] = frame.PixelSpacing;
  sidecar["samples"] = { { "reference", renderer->GetReferenceSampleCount() },
                         { "dependent", renderer->GetDependentSampleCount() } };
  return sidecar;
}

/** The outputs in the sidecar, and one sidecar beside each picture. */
void
WriteSidecars(const RenderDescription & o, const RenderPlan & plan, Json & sidecar, AtomicOutputs & files)
{
  Json outputsJson;
  for (const auto & out : plan.Outputs)
    outputsJson[out.first.substr(2)] = out.second;
  sidecar["outputs"] = outputsJson;
  for (const auto & out : plan.Outputs)
  {
    if (IsPicturePath(out.second))
    {
      Json s = sidecar;
      s["picture"] = out.second;
      s["picture_kind"] = out.first == "--output" ? o.Mode : out.first.substr(9);
      files.WriteText(s.dump(2) + "\n", SidecarPath(out.second));
    }
  }
}

/** The intermediate image as the option's file: a picture over the background, or the float RGBA. */
void
WriteIntermediate(AtomicOutputs & files, const RenderPlan & plan, RGBAImageType * image, const std::string & path)
{
  if (IsPicturePath(path))
  {
    files.Write(ToPicture(CompositeOverBackground(image, plan.BackgroundColor)), path);
  }
  else
  {
    files.Write(image, path);
  }
}
} // namespace

RenderResult
RunPreparedRender(const RenderDescription & o, RenderPlan & plan)
{
  const auto & renderer = plan.Renderer;
  const auto startRender = SceneClock::now();
  renderer->Update();
  const double renderMs = MillisecondsSince(startRender);

  const auto startFusion = SceneClock::now();
  RGBImageType::Pointer picture =
    MakePicture(o, plan, renderer->GetReferenceOutput(), renderer->GetDependentOutput());
  CursorPixels cursorPixels;
  CursorStyle cursorStyle;
  if (o.WithSlices && plan.Cursor.empty())
  {
    const auto box = DomainBox(plan.Reference); // the shared cursor defaults to the domain's centre
    plan.Cursor = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]) };
  }
  if (!plan.Cursor.empty())
  {
    const CameraFrame & f = renderer->GetCameraFrame();
    cursorStyle.HalfLengthMm =
      o.CursorLength > 0.0 ? o.CursorLength : kCursorLengthFraction * f.PixelSpacing * static_cast<double>(f.Width);
    cursorPixels = DrawCursor(picture, f, renderer->GetTerminationPointOutput(),
                              { { plan.Cursor[0], plan.Cursor[1], plan.Cursor[2] } }, cursorStyle);
  }
  const double fusionMs = MillisecondsSince(startFusion);

  RenderResult result;
  result.Sidecar = SidecarJson(o, plan, cursorStyle, cursorPixels);
  if (o.WithSlices)
  {
    // The slices show the volumes as rendered (after any window or gradient weighting).
    SlicePanelOptions so;
    so.Cursor = { { plan.Cursor[0], plan.Cursor[1], plan.Cursor[2] } };
    so.Radiological = o.Display == "radiological";
    so.Saturation = o.Saturation;
    // The panel follows the picture's map; weighted fusion has no colour table, so its panel keeps
    // the HSV one, as before.
    so.ColorMap =
      o.Fusion == "perceptual" ? FusionColorMapEnums::ColorMap::Perceptual : FusionColorMapEnums::ColorMap::HSV;
    Json info;
    result.Picture =
      SideBySide(ToPicture(picture), SlicePanel(plan.Reference, plan.Dependent, plan.Transform, so, info));
    result.Sidecar["parameters"]["slices"] = info;
  }
  else
  {
    result.Picture = ToPicture(picture);
  }
  result.Reference = renderer->GetReferenceOutput();
  result.Dependent = renderer->GetDependentOutput();
  result.Depth = renderer->GetTerminationDepthOutput();
  result.Termination = renderer->GetTerminationPointOutput();
  result.Sidecar["timings_ms"] = { { "read", plan.ReadMs },
                                   { "precompute", renderer->GetPrecomputeMilliseconds() },
                                   { "render", renderMs },
                                   { "reference_pass", renderer->GetReferencePassMilliseconds() },
                                   { "dependent_pass", renderer->GetDependentPassMilliseconds() },
                                   { "fusion", fusionMs } };
  return result;
}

void
WriteRenderResult(const RenderDescription & o, const RenderPlan & plan, RenderResult & result,
                  SceneClock::time_point start)
{
  AtomicOutputs files;
  const auto startWrite = SceneClock::now();
  files.Write(result.Picture, o.Output);
  if (!o.OutReference.empty())
    WriteIntermediate(files, plan, result.Reference, o.OutReference);
  if (!o.OutDependent.empty())
    WriteIntermediate(files, plan, result.Dependent, o.OutDependent);
  if (!o.OutDepth.empty())
    files.Write(result.Depth, o.OutDepth);
  if (!o.OutTermination.empty())
    files.Write(result.Termination, o.OutTermination);
  Json & timings = result.Sidecar["timings_ms"];
  timings["write"] = MillisecondsSince(startWrite);
  timings["total"] = MillisecondsSince(start);
  WriteSidecars(o, plan, result.Sidecar, files);
  files.Commit();
}

} // namespace depvr
