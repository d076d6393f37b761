// depvr render, bench and pick: from the checked options to a configured renderer: the volumes
// read and preprocessed, the transfer functions, the camera (depvrRenderScene.h).
#include "depvrRenderScene.h"

#include "depvrBackgroundEstimate.h"
#include "depvrCommandLineParsing.h"
#include "depvrHSVFusionImageFilter.h"
#include "depvrPerceptualFusionImageFilter.h"
#include "depvrPictures.h"
#include "depvrProgressPrinter.h"
#include "depvrSigmoidTransferFunction.h"
#include "depvrToleranceSettings.h"
#include "depvrVolumeStatistics.h"
#include "depvrWeightedFusionImageFilter.h"
#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

namespace depvr
{
using Json = nlohmann::json;
namespace
{
std::string
Describe(const PiecewiseLinearTransferFunction & f, bool opacity)
{
  std::ostringstream s;
  s << std::setprecision(6);
  if (opacity)
  {
    for (std::size_t i = 0; i < f.GetOpacityPoints().size(); ++i)
    {
      const auto & p = f.GetOpacityPoints()[i];
      s << (i ? "," : "") << p.Value << ':' << p.Opacity;
    }
  }
  else
  {
    for (std::size_t i = 0; i < f.GetColorPoints().size(); ++i)
    {
      const auto & p = f.GetColorPoints()[i];
      s << (i ? "," : "") << p.Value << ':' << p.Color[0] << ':' << p.Color[1] << ':' << p.Color[2];
    }
  }
  return s.str();
}

/** The background estimate as the sidecar reports it. */
Json
BackgroundJson(const BackgroundEstimate & b)
{
  return { { "level", b.Level }, { "noise", b.Noise }, { "threshold", b.Threshold }, { "noisy", b.Noisy },
           { "fraction", b.Fraction } };
}

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
GreyRamp(const std::array<double, 2> & range, double lowGrey)
{
  return { { range[0], { { lowGrey, lowGrey, lowGrey } } }, { range[1], { { 1.0, 1.0, 1.0 } } } };
}
} // namespace

void
ReadRenderInputs(const RenderDescription & o, RenderPlan & plan)
{
  plan.Threads = o.Threads > 0 ? o.Threads : std::max(1u, std::thread::hardware_concurrency());
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(plan.Threads);

  plan.StartRead = SceneClock::now();
  // Volumes held in memory are used as they are: nothing below changes a volume in place (the
  // window and the gradient weighting make new ones), so the const_cast is only for the plan's type.
  if (o.ReferenceImage)
  {
    plan.Reference = const_cast<VolumeType *>(o.ReferenceImage.GetPointer());
  }
  else
  {
    plan.Reference = ReadVolume(o.Reference, plan.ReferenceRead);
  }
  if (o.DependentImage)
  {
    plan.Dependent = const_cast<VolumeType *>(o.DependentImage.GetPointer());
  }
  else if (!o.Dependent.empty())
  {
    plan.Dependent = ReadVolume(o.Dependent, plan.DependentRead);
  }
  // A volume one voxel thick has a domain of no thickness (DESIGN.md: the box of voxel centres):
  // rays cross it over no path, so it renders as nothing. Not an error (the filter is defined
  // there), but a user with a single slice should hear why the picture is empty.
  for (const auto & in : { std::make_pair(&o.Reference, plan.Reference.GetPointer()),
                           std::make_pair(&o.Dependent, plan.Dependent.GetPointer()) })
  {
    if (!in.second)
      continue;
    const auto size = in.second->GetLargestPossibleRegion().GetSize();
    for (unsigned a = 0; a < 3; ++a)
      if (size[a] < 2)
      {
        std::cerr << "depvr: warning: " << *in.first << " has one voxel along axis " << a
                  << ": its domain has no thickness there, so the 3D picture shows nothing of it"
                  << " (depvr slices shows a single slice)" << std::endl;
        break;
      }
  }
  // Preprocessing: the gradient is taken on the reference before its window (thesis 5.2.4).
  {
    VolumeType::Pointer windowed;
    if (!plan.RefWindow.empty())
      windowed = ApplyWindowLevel(plan.Reference, plan.RefWindow[0], plan.RefWindow[1], plan.RefWindowMode);
    if (o.GradientWeight > 0.0)
    {
      auto weighting = GradientWeightingImageFilter::New();
      weighting->SetReferenceImage(plan.Reference);
      if (windowed)
        weighting->SetValueImage(windowed);
      weighting->SetWeight(o.GradientWeight);
      weighting->SetSigmaMm(o.GradientSigma);
      weighting->Update();
      windowed = weighting->GetOutput();
      windowed->DisconnectPipeline();
    }
    if (windowed)
      plan.Reference = windowed;
    if (plan.Dependent && !plan.DepWindow.empty())
      plan.Dependent =
        ApplyWindowLevel(plan.Dependent, plan.DepWindow[0], plan.DepWindow[1], plan.DepWindowMode);
  }
  if (o.TransformObject)
  {
    plan.Transform = o.TransformObject;
  }
  else if (!o.Transform.empty())
  {
    plan.Transform = ReadAffineTransform(o.Transform);
  }
  plan.ReadMs = MillisecondsSince(plan.StartRead);
  {
    // The longest ray is the reference domain's diagonal.
    const auto corners = DependentRenderingImageFilter::DomainCorners(plan.Reference);
    double diagonal = 0.0;
    for (const auto & a : corners)
      for (const auto & b : corners)
        diagonal = std::max(diagonal, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    if (diagonal / o.Step > kMaximumSamplesPerRay)
    {
      std::ostringstream msg;
      msg << "rays of up to " << diagonal << " mm would take " << diagonal / o.Step << " samples each, above "
          << kMaximumSamplesPerRay << "; use a larger step";
      throw UserError("--step", msg.str());
    }
  }
}

void
BuildTransferFunctions(const RenderDescription & o, RenderPlan & plan)
{
  // Transfer functions: the user's, or defaults from the data.
  {
    // A noisy background (a whole-head MRI) is left out of the percentiles and made transparent.
    const BackgroundEstimate background = EstimateBackground(plan.Reference);
    plan.TransferFunctionJson["reference_background"] = BackgroundJson(background);
    const auto p = ForegroundPercentiles(plan.Reference, background, { kColorLowPercentile, kRefOpacityLowPercentile,
                                                                       kRefOpacityHighPercentile, kColorHighPercentile });
    if (plan.Materials)
    {
      plan.RefFunction = plan.Materials;
      plan.TransferFunctionJson["reference_materials"] = o.RefMaterials;
    }
    else
    {
      auto f = PiecewiseLinearTransferFunction::New();
      if (plan.RefOpacity.empty())
      {
        auto range = DefaultRampRange(plan.Reference, p[1], p[2], 1e-6 * std::max(1.0, std::abs(p[1])));
        if (background.Noisy && range[0] < background.Threshold)
        {
          // Opacity 0 at and below the threshold: the noise is empty for skipping too.
          range[0] = background.Threshold;
          range[1] = std::max(range[1], range[0] + 1e-6 * std::max(1.0, std::abs(range[0])));
        }
        plan.RefOpacity = { { range[0], 0.0 }, { range[1], kRefOpacityDefault } };
      }
      f->SetOpacityPoints(plan.RefOpacity);
      f->SetColorPoints(plan.RefColor.empty()
                          ? GreyRamp(DefaultRampRange(plan.Reference, p[0], p[3], 1.0), 0.3)
                          : plan.RefColor);
      plan.RefFunction = f;
      plan.TransferFunctionJson["reference_opacity"] = Describe(*f, true);
      plan.TransferFunctionJson["reference_color"] = Describe(*f, false);
    }
  }
  if (plan.Dependent)
  {
    // A noisy background (every reconstructed PET) is left out of the percentiles, and the
    // default sigmoid is exactly 0 at and below its threshold: a sigmoid is never 0, so noise
    // everywhere made the whole field of view a fog that no block could skip.
    const BackgroundEstimate background = EstimateBackground(plan.Dependent);
    plan.TransferFunctionJson["dependent_background"] = BackgroundJson(background);
    const auto p = ForegroundPercentiles(
      plan.Dependent, background, { kColorLowPercentile, 50.0, kDepSigmoidOffsetPercentile, 95.0, kColorHighPercentile });
    const auto colors = plan.DepColor.empty()
                          ? GreyRamp(DefaultRampRange(plan.Dependent, p[0], p[4], 1.0), 0.0)
                          : plan.DepColor;
    if (!plan.DepOpacity.empty())
    {
      auto f = PiecewiseLinearTransferFunction::New();
      f->SetOpacityPoints(plan.DepOpacity);
      f->SetColorPoints(colors);
      plan.DepFunction = f;
      plan.TransferFunctionJson["dependent_opacity"] = Describe(*f, true);
    }
    else
    {
      auto f = SigmoidTransferFunction::New();
      double offset = p[2], slope = 0.0;
      if (!plan.Sigmoid.empty())
      {
        offset = plan.Sigmoid[0];
        slope = plan.Sigmoid[1];
      }
      else
      {
        // P95 - P50, or when those tie (piecewise-constant data) the P1..P99 range, or the
        // offset's magnitude: a slope in the volume's own unit, so that the same PET in Bq/ml
        // and in MBq/ml gives the same picture (a fixed slope of 1 made MBq data a uniform fog).
        double spread = p[3] - p[1];
        if (!(spread > 0.0))
          spread = p[4] - p[0];
        if (!(spread > 0.0))
          spread = std::abs(offset);
        slope = spread > 0.0 ? 4.0 / spread : 1.0;
      }
      f->SetOffset(offset);
      f->SetSlope(slope);
      f->SetMaximumOpacity(o.DepSigmoidMax);
      f->SetColorPoints(colors);
      plan.DepFunction = f;
      plan.TransferFunctionJson["dependent_sigmoid"] = { { "offset", offset },
                                                         { "slope", slope },
                                                         { "maximum", o.DepSigmoidMax } };
      if (plan.Sigmoid.empty() && background.Noisy)
      {
        f->SetLowerCutoff(background.Threshold);
        plan.TransferFunctionJson["dependent_sigmoid"]["cutoff"] = background.Threshold;
      }
    }
    auto c = PiecewiseLinearTransferFunction::New();
    c->SetColorPoints(colors);
    plan.TransferFunctionJson["dependent_color"] = Describe(*c, false);
  }
}

void
ConfigureRenderer(const RenderDescription & o, RenderPlan & plan)
{
  auto camera = Camera::New();
  camera->SetView(plan.View);
  camera->SetAzimuth(o.Azimuth);
  camera->SetElevation(o.Elevation);
  camera->SetZoom(o.Zoom);
  camera->SetPan(plan.Pan);
  plan.RenderCamera = camera;

  auto renderer = DependentRenderingImageFilter::New();
  renderer->SetReferenceImage(plan.Reference);
  if (plan.Dependent && plan.NeedDependent)
  {
    renderer->SetDependentImage(plan.Dependent);
  }
  renderer->SetTransform(plan.Transform);
  renderer->SetCamera(camera);
  renderer->SetReferenceTransferFunction(plan.RefFunction);
  renderer->SetDependentTransferFunction(plan.DepFunction);
  renderer->SetSize(plan.PictureSize);
  renderer->SetStep(o.Step);
  renderer->SetThreshold(o.Threshold);
  renderer->SetShading(o.Shading == "on");
  renderer->SetPhong(plan.Phong);
  renderer->SetMode(plan.Mode);
  renderer->SetDepthLimit(plan.DepthLimit);
  renderer->SetEmptySpaceSkipping(o.Skipping == "on");
  renderer->SetVectorized(o.Vectorize == "on");
  renderer->SetReferenceColorRequired(!o.OutReference.empty());
  renderer->SetClipBox(plan.ClipBox);
  renderer->SetCutBox(plan.CutBox);
  renderer->SetSearchDepth(plan.SearchDepth);
  renderer->SetDependentCompositing(plan.Compositing);
  // More work units than threads balance rays of unequal length (ITK caps them at 128 in all):
  // with 32 per thread two threads wait for 0.6% of their time in a 512x512 frame's pass, with 16
  // for 1.0%, with 8 pieces in all 4.5%. One thread takes one piece (ITK's pool runs the first
  // piece on the calling thread, beside the others).
  renderer->SetNumberOfWorkUnits(
    plan.Threads == 1
      ? 1u
      : std::min<unsigned int>(plan.Threads * 32, static_cast<unsigned int>(plan.PictureSize[1])));
  if (ProgressWanted(o.Progress))
  {
    auto printer = ProgressPrinter::New();
    renderer->AddObserver(itk::ProgressEvent(), printer);
    renderer->AddObserver(itk::EndEvent(), printer);
  }
  plan.Renderer = renderer;
  if (o.Tolerance > 0.0)
  {
    if (o.Given.count("step"))
    {
      // Precedence (docs/accuracy.md): the explicit step, with the model's floors, as without
      // --tolerance.
      std::cerr << "depvr: warning: --step given: --tolerance " << o.Tolerance << " is not applied" << std::endl;
    }
    else
    {
      // The step is found on the view's preview pictures (ChooseToleranceSettings).
      const ToleranceSettings t = ChooseToleranceSettings(
        o.Tolerance, renderer,
        [&o, &plan](const RGBAImageType * reference, const RGBAImageType * dependent) {
          return MakePicture(o, plan, reference, dependent);
        },
        LongestRayMm(plan.Reference));
      renderer->SetStep(t.Step);
      renderer->SetReferenceOpacityFloor(t.ReferenceFloor);
      renderer->SetDependentOpacityFloor(t.DependentFloor);
      plan.ToleranceApplied = true;
      plan.ToleranceJson = { { "steps_tried_mm", t.StepsTried },
                             { "estimated_rmse_grey", t.EstimatedRmse },
                             { "estimated_p99_grey", t.EstimatedP99 },
                             { "floor_error_rmse_grey", t.FloorRmse },
                             { "floor_error_p99_grey", t.FloorP99 } };
    }
  }
}

RGBImageType::Pointer
MakePicture(const RenderDescription & o, const RenderPlan & plan, const RGBAImageType * referenceImage,
            const RGBAImageType * dependentImage)
{
  if (plan.Mode == DependentRenderingEnums::Mode::Fused)
  {
    if (o.Fusion == "perceptual")
    {
      auto fusion = PerceptualFusionImageFilter::New();
      fusion->SetReferenceImage(referenceImage);
      fusion->SetDependentImage(dependentImage);
      fusion->SetSaturation(o.Saturation);
      fusion->SetBackground(plan.BackgroundColor);
      fusion->Update();
      return fusion->GetOutput();
    }
    if (o.Fusion == "hsv")
    {
      auto fusion = HSVFusionImageFilter::New();
      fusion->SetReferenceImage(referenceImage);
      fusion->SetDependentImage(dependentImage);
      fusion->SetSaturation(o.Saturation);
      fusion->SetBackground(plan.BackgroundColor);
      fusion->Update();
      return fusion->GetOutput();
    }
    else
    {
      auto fusion = WeightedFusionImageFilter::New();
      fusion->SetReferenceImage(referenceImage);
      fusion->SetDependentImage(dependentImage);
      fusion->SetReferenceWeight(plan.Weights[0]);
      fusion->SetDependentWeight(plan.Weights[1]);
      fusion->SetBackground(plan.BackgroundColor);
      fusion->Update();
      return fusion->GetOutput();
    }
  }
  else if (plan.Mode == DependentRenderingEnums::Mode::Reference)
  {
    return CompositeOverBackground(referenceImage, plan.BackgroundColor);
  }
  else
  {
    return CompositeOverBackground(dependentImage, plan.BackgroundColor);
  }
}


RenderPlan
PrepareRender(const RenderDescription & d, RenderCommand command, const RenderCommandChecks & checks)
{
  RenderPlan plan;
  ValidateRenderDescription(d, command, plan, checks);
  ReadRenderInputs(d, plan);
  BuildTransferFunctions(d, plan);
  ConfigureRenderer(d, plan);
  return plan;
}

} // namespace depvr
