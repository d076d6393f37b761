// The viewer's state without Qt (depvrViewerSession.h).
#include "depvrViewerSession.h"

#include "depvrError.h"
#include "depvrPictures.h"
#include "depvrSceneFile.h"
#include "depvrVolumeStatistics.h"
#include "depvrWindowLevelImageFilter.h"
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace depvr
{
namespace
{
/** The options whose change needs new transfer functions (BuildTransferFunctions reads them, or
 * the volumes they are computed from). */
const std::set<std::string> kTransferFunctionKeys = {
  "ref-opacity", "ref-color",     "ref-materials",   "dep-opacity",     "dep-color",       "dep-sigmoid",
  "dep-sigmoid-max", "ambient",   "diffuse",         "specular",        "exponent",        "ref-window",
  "ref-window-mode", "dep-window", "dep-window-mode", "gradient-weight", "gradient-sigma"
};
/** The options that name what is read: a change opens the pair again. */
const std::set<std::string> kInputKeys = { "reference",        "dependent",        "transform",       "reference-frame",
                                           "dependent-frame",  "reference-series", "dependent-series", "memory-limit" };

nlohmann::json
Without(nlohmann::json scene, const std::set<std::string> & keys, bool keep)
{
  nlohmann::json out = nlohmann::json::object();
  for (const auto & item : scene.items())
    if ((keys.count(item.key()) != 0) == keep)
      out[item.key()] = item.value();
  return out;
}

/** The reference function with new opacity points and the previous one's colour points: what
 * BuildTransferFunctions gives for an explicit --ref-opacity when nothing else changed (the colour
 * points come from the same data or --ref-color), without its percentiles of both volumes
 * (hundreds of milliseconds per ramp-editor move on a whole brain). Updates the sidecar's
 * description of it (6 digits, as BuildTransferFunctions writes it). */
TransferFunction::Pointer
WithReferenceOpacity(const PiecewiseLinearTransferFunction & previous,
                     const std::vector<PiecewiseLinearTransferFunction::OpacityPoint> & points, nlohmann::json & json)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints(points);
  f->SetColorPoints(previous.GetColorPoints());
  std::ostringstream s;
  s << std::setprecision(6);
  for (std::size_t i = 0; i < f->GetOpacityPoints().size(); ++i)
    s << (i ? "," : "") << f->GetOpacityPoints()[i].Value << ':' << f->GetOpacityPoints()[i].Opacity;
  json["reference_opacity"] = s.str();
  return f;
}

std::array<double, 2>
DefaultSliceWindow(const VolumeType * image)
{
  // As `depvr slices` (SlicePanel): P1, P99 of the non-zero voxels.
  const auto p = NonZeroPercentiles(image, { 1.0, 99.0 });
  const auto range = DefaultRampRange(image, p[0], p[1], 1.0);
  return { { range[0], range[1] } };
}
} // namespace

bool
IsCameraKey(const std::string & key)
{
  return key == "azimuth" || key == "elevation" || key == "zoom" || key == "pan" || key == "size" || key == "step" ||
         key == "view";
}

void
ViewerSession::Prepare(const RenderDescription & d, RenderPlan & plan, const RenderPlan * previous) const
{
  ValidateRenderDescription(d, RenderCommand::View, plan);
  RenderDescription m = d;
  m.ReferenceImage = m_Reference;
  m.DependentImage = m_Dependent;
  m.TransformObject = m_Transform;
  ReadRenderInputs(m, plan);
  bool sameFunctions = false, onlyReferenceOpacity = false;
  const PiecewiseLinearTransferFunction * previousRamp = nullptr;
  if (previous)
  {
    const nlohmann::json now = Without(ToSceneJson(d, RenderCommand::View), kTransferFunctionKeys, true);
    const nlohmann::json before = Without(ToSceneJson(m_Description, RenderCommand::View), kTransferFunctionKeys, true);
    sameFunctions = now == before;
    previousRamp = dynamic_cast<const PiecewiseLinearTransferFunction *>(previous->RefFunction.GetPointer());
    onlyReferenceOpacity = !sameFunctions && !d.RefOpacity.empty() && previousRamp && !plan.Materials &&
                           Without(now, { "ref-opacity" }, false) == Without(before, { "ref-opacity" }, false);
  }
  if (onlyReferenceOpacity)
  {
    // A new explicit --ref-opacity and no other transfer-function option: the dependent's function
    // stays, the reference's takes the new points (WithReferenceOpacity).
    plan.TransferFunctionJson = previous->TransferFunctionJson;
    plan.RefFunction = WithReferenceOpacity(*previousRamp, plan.RefOpacity, plan.TransferFunctionJson);
    plan.DepFunction = previous->DepFunction;
  }
  else if (sameFunctions)
  {
    // Data-derived defaults take percentiles of the whole volumes: hundreds of milliseconds that
    // a change of mode or threshold does not need.
    plan.RefFunction = previous->RefFunction;
    plan.DepFunction = previous->DepFunction;
    plan.TransferFunctionJson = previous->TransferFunctionJson;
  }
  else
  {
    BuildTransferFunctions(m, plan);
  }
  ConfigureRenderer(m, plan);
}

void
ViewerSession::Open(const RenderDescription & d)
{
  if (d.Dependent.empty() && !d.DependentImage)
    throw UserError("--dependent", "the viewer needs a dependent volume (the slices fuse the pair)");
  RenderPlan checked;
  ValidateRenderDescription(d, RenderCommand::View, checked);
  VolumeType::Pointer reference = d.ReferenceImage ? VolumeType::Pointer(const_cast<VolumeType *>(d.ReferenceImage.GetPointer()))
                                                  : ReadVolume(d.Reference, checked.ReferenceRead);
  VolumeType::Pointer dependent = d.DependentImage ? VolumeType::Pointer(const_cast<VolumeType *>(d.DependentImage.GetPointer()))
                                                  : ReadVolume(d.Dependent, checked.DependentRead);
  AffineTransformType::ConstPointer transform = d.TransformObject;
  if (!transform && !d.Transform.empty())
    transform = ReadAffineTransform(d.Transform);

  ViewerSession next; // everything built aside, so that a failure leaves this session as it was
  next.m_Reference = reference;
  next.m_Dependent = dependent;
  next.m_Transform = transform;
  RenderDescription kept = d;
  kept.ReferenceImage = nullptr;
  kept.DependentImage = nullptr;
  kept.TransformObject = nullptr;
  next.Prepare(kept, next.m_Plan, nullptr);
  next.m_Description = kept;
  next.SetSliceWindows(DefaultSliceWindow(reference), DefaultSliceWindow(dependent));
  {
    const float * v = reference->GetBufferPointer();
    const std::size_t n = reference->GetBufferedRegion().GetNumberOfPixels();
    double low = HUGE_VAL, high = -HUGE_VAL;
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(v[i]))
      {
        low = std::min(low, static_cast<double>(v[i]));
        high = std::max(high, static_cast<double>(v[i]));
      }
    next.m_ReferenceRange = low < high ? std::array<double, 2>{ { low, high } }
                                       : std::array<double, 2>{ { std::isfinite(low) ? low : 0.0, (std::isfinite(low) ? low : 0.0) + 1.0 } };
  }

  std::lock_guard<std::mutex> lock(m_Mutex);
  m_Reference = next.m_Reference;
  m_Dependent = next.m_Dependent;
  m_Transform = next.m_Transform;
  m_Plan = next.m_Plan;
  m_Description = next.m_Description;
  m_SliceReference = next.m_SliceReference;
  m_SliceDependent = next.m_SliceDependent;
  m_ReferenceWindow = next.m_ReferenceWindow;
  m_DependentWindow = next.m_DependentWindow;
  m_ReferenceRange = next.m_ReferenceRange;
}

void
ViewerSession::Apply(const RenderDescription & d)
{
  const nlohmann::json now = ToSceneJson(d, RenderCommand::View);
  nlohmann::json before;
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    before = ToSceneJson(m_Description, RenderCommand::View);
  }
  if (Without(now, kInputKeys, true) != Without(before, kInputKeys, true))
  {
    Open(d);
    return;
  }
  std::set<std::string> camera;
  for (const auto & item : now.items())
    if (IsCameraKey(item.key()))
      camera.insert(item.key());
  for (const auto & item : before.items())
    if (IsCameraKey(item.key()))
      camera.insert(item.key());
  // The renderer reads its clip box every frame (the sample runs of each ray), so clipping, like
  // the cursor, needs no new renderer; "x<cursor" planes follow the cursor through the checked box.
  for (const char * key : { "cursor", "clip-box", "clip-plane" })
    camera.insert(key);
  if (Without(now, camera, false) == Without(before, camera, false))
  {
    // The camera, the cursor and clipping only: the prepared renderer stays (its block grids and
    // tables: 76 ms to build again on the real pair).
    RenderPlan checked;
    ValidateRenderDescription(d, RenderCommand::View, checked);
    std::lock_guard<std::mutex> lock(m_Mutex);
    m_Plan.Cursor = checked.Cursor;
    m_Plan.View = checked.View;
    m_Plan.Pan = checked.Pan;
    m_Plan.ClipBox = checked.ClipBox;
    m_Plan.Renderer->SetClipBox(checked.ClipBox);
    m_Description = d;
    return;
  }
  // The ramp editor's drag: only --ref-opacity changed (to explicit points). The renderer stays
  // too, with the new function (its table is rebuilt for it, its block grids kept); not with
  // --tolerance, whose opacity floors ConfigureRenderer derives from the functions.
  camera.insert("ref-opacity");
  const auto * ramp = dynamic_cast<const PiecewiseLinearTransferFunction *>(m_Plan.RefFunction.GetPointer());
  if (!d.RefOpacity.empty() && d.RefMaterials.empty() && ramp && !m_Plan.ToleranceApplied &&
      d.Tolerance == 0.0 && !d.Given.count("tolerance") && Without(now, camera, false) == Without(before, camera, false))
  {
    RenderPlan checked;
    ValidateRenderDescription(d, RenderCommand::View, checked);
    std::lock_guard<std::mutex> lock(m_Mutex);
    nlohmann::json json = m_Plan.TransferFunctionJson;
    TransferFunction::Pointer f = WithReferenceOpacity(*ramp, checked.RefOpacity, json);
    m_Plan.Cursor = checked.Cursor;
    m_Plan.View = checked.View;
    m_Plan.Pan = checked.Pan;
    m_Plan.ClipBox = checked.ClipBox;
    m_Plan.RefOpacity = checked.RefOpacity;
    m_Plan.RefFunction = f;
    m_Plan.TransferFunctionJson = json;
    m_Plan.Renderer->SetClipBox(checked.ClipBox);
    m_Plan.Renderer->SetReferenceTransferFunction(f);
    m_Description = d;
    return;
  }
  RenderPlan plan;
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    Prepare(d, plan, &m_Plan);
  }
  std::lock_guard<std::mutex> lock(m_Mutex);
  m_Plan = plan;
  m_Description = d;
}

RenderDescription
ViewerSession::Description() const
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  return m_Description;
}

nlohmann::json
ViewerSession::TransferFunctionJson() const
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  return m_Plan.TransferFunctionJson;
}

namespace
{
/** The camera, size and step of a request on the prepared renderer, as ConfigureRenderer sets them. */
void
SetFrame(RenderPlan & plan, RenderDescription & d, const ViewerFrameRequest & r)
{
  d.Azimuth = r.Azimuth;
  d.Elevation = r.Elevation;
  d.Zoom = r.Zoom;
  if (r.Pan != Vector3d{ { 0, 0, 0 } } || !d.Pan.empty())
  {
    std::ostringstream pan;
    pan << std::setprecision(17) << r.Pan[0] << ',' << r.Pan[1] << ',' << r.Pan[2];
    d.Pan = pan.str();
  }
  d.Step = r.Step;
  d.Size = std::to_string(r.Width) + "x" + std::to_string(r.Height);
  plan.RenderCamera->SetView(plan.View);
  plan.RenderCamera->SetAzimuth(r.Azimuth);
  plan.RenderCamera->SetElevation(r.Elevation);
  plan.RenderCamera->SetZoom(r.Zoom);
  plan.RenderCamera->SetPan(r.Pan);
  plan.Pan = r.Pan;
  plan.PictureSize[0] = r.Width;
  plan.PictureSize[1] = r.Height;
  plan.Renderer->SetSize(plan.PictureSize);
  plan.Renderer->SetStep(r.Step);
  plan.Renderer->SetNumberOfWorkUnits(
    plan.Threads == 1 ? 1u : std::min<unsigned int>(plan.Threads * 32, static_cast<unsigned int>(r.Height)));
}
} // namespace

ViewerFrame
ViewerSession::RenderFrame(const ViewerFrameRequest & request)
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  ViewerFrame frame;
  frame.Request = request;
  RenderDescription d = m_Description;
  SetFrame(m_Plan, d, request);
  const auto start = SceneClock::now();
  RenderResult result = RunPreparedRender(d, m_Plan);
  frame.Picture = result.Picture;
  frame.Milliseconds = MillisecondsSince(start);
  frame.Frame = m_Plan.Renderer->GetCameraFrame();
  return frame;
}

DependentRenderingImageFilter::PickResult
ViewerSession::Pick(const ViewerFrameRequest & request, unsigned int u, unsigned int v)
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  RenderDescription d = m_Description;
  SetFrame(m_Plan, d, request);
  return m_Plan.Renderer->Pick(u, v);
}

CameraFrame
ViewerSession::FrameOf(const ViewerFrameRequest & r) const
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  auto camera = Camera::New();
  camera->SetView(m_Plan.View);
  camera->SetAzimuth(r.Azimuth);
  camera->SetElevation(r.Elevation);
  camera->SetZoom(r.Zoom);
  camera->SetPan(r.Pan);
  return camera->ComputeFrame(DependentRenderingImageFilter::DomainCorners(m_Reference), r.Width, r.Height);
}

void
ViewerSession::SetSliceWindows(const std::array<double, 2> & reference, const std::array<double, 2> & dependent)
{
  if (!(reference[1] > reference[0]) || !(dependent[1] > dependent[0]))
    throw UserError("window", "LOW must be below HIGH");
  if (!m_SliceReference || reference != m_ReferenceWindow)
    m_SliceReference = ApplyWindowLevel(m_Reference, reference[0], reference[1], WindowLevelEnums::Mode::Clamp);
  if (!m_SliceDependent || dependent != m_DependentWindow)
    m_SliceDependent = ApplyWindowLevel(m_Dependent, dependent[0], dependent[1], WindowLevelEnums::Mode::Clamp);
  m_ReferenceWindow = reference;
  m_DependentWindow = dependent;
}

FusionColorMapEnums::ColorMap
ViewerSession::SliceColorMap() const
{
  // As render --with-slices: weighted fusion has no colour table, its slices keep the HSV one.
  std::lock_guard<std::mutex> lock(m_Mutex);
  return m_Description.Fusion == "perceptual" ? FusionColorMapEnums::ColorMap::Perceptual
                                              : FusionColorMapEnums::ColorMap::HSV;
}

PictureType::Pointer
ViewerSession::Slice(SliceOrientation orientation, const std::array<double, 3> & cursor, bool radiological,
                     SliceGeometry & geometry)
{
  const auto s = m_Reference->GetSpacing();
  const double spacing = std::min(s[0], std::min(s[1], s[2]));
  geometry = MakeSliceGeometry(orientation, DomainBox(m_Reference), cursor, spacing, radiological);
  double saturation;
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    saturation = m_Description.Saturation;
  }
  return ToPicture(FusedSlice(m_SliceReference, m_SliceDependent, m_Transform, geometry, saturation, SliceColorMap()));
}

CursorReport
ViewerSession::ReportAt(const std::array<double, 3> & lps) const
{
  CursorReport r;
  r.LPS = lps;
  r.RAS = { { -lps[0], -lps[1], lps[2] } };
  auto index = [](const VolumeType * image, const itk::Point<double, 3> & p, std::array<long, 3> & out) {
    itk::ContinuousIndex<double, 3> c;
    image->TransformPhysicalPointToContinuousIndex(p, c);
    const auto size = image->GetLargestPossibleRegion().GetSize();
    bool inside = true;
    for (unsigned a = 0; a < 3; ++a)
    {
      out[a] = std::lround(c[a]);
      inside = inside && out[a] >= 0 && out[a] < static_cast<long>(size[a]);
    }
    return inside;
  };
  itk::Point<double, 3> p;
  for (unsigned a = 0; a < 3; ++a)
    p[a] = lps[a];
  r.InsideReference = index(m_Reference, p, r.ReferenceIndex);
  r.ReferenceValue = SampleVolume(m_Reference, lps);
  const itk::Point<double, 3> q = m_Transform ? m_Transform->TransformPoint(p) : p;
  r.InsideDependent = index(m_Dependent, q, r.DependentIndex);
  r.DependentValue = SampleVolume(m_Dependent, { { q[0], q[1], q[2] } });
  return r;
}

std::array<double, 3>
ViewerSession::DomainCentre() const
{
  const auto box = DomainBox(m_Reference);
  return { { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]) } };
}

} // namespace depvr
