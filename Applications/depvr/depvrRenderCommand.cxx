#include "depvrCLI.h"
#include "depvrBench.h"
#include "depvrCommands.h"
#include "depvrCursorOverlay.h"
#include "depvrSlicePanel.h"
#include "depvrDependentRenderingImageFilter.h"
#include "itkLinearInterpolateImageFunction.h"
#include "depvrGradientWeightingImageFilter.h"
#include "depvrWindowLevelImageFilter.h"
#include "depvrHSVFusionImageFilter.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPictures.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrScene.h"
#include "depvrSigmoidTransferFunction.h"
#include "depvrVolumeIO.h"
#include "depvrVolumeStatistics.h"
#include "depvrWeightedFusionImageFilter.h"
#include "itkCommand.h"
#include "itkMultiThreaderBase.h"
#include "nlohmann/json.hpp"
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits.h>
#include <sstream>
#include <stdlib.h>
#include <thread>

namespace depvr
{
namespace
{
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

double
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

const char * kDefaultsHelp = R"(
Default transfer functions, from percentiles P of the volume's finite non-zero voxels:
  reference opacity  P10:0, P50:0.6 per mm          reference colour  P1:0.3 grey -> P99:white
  dependent opacity  sigmoid, offset P75, slope 4/(P95-P50) (4/(P99-P1) if tied), maximum 0.3 per mm
  dependent colour   P1:black -> P99:white (the grey level that HSV fusion turns into hue)
Where the two percentiles of a ramp coincide at v (a 0/1 mask), the ramp runs from the volume's
minimum (0 for a mask) up to v, so that v is opaque and white.
Opacity is per mm of ray path (DESIGN.md); v in the volume's own units.
With --ref-window/--dep-window or --gradient-weight, the volume is first mapped onto [0,1]
(window/level: clamp = thesis fig. 5.12, zero = fig. 5.13; gradient weighting: thesis 5.2.4,
(1-w) N(reference) + w N(|grad G_sigma * reference|)) and v refers to that [0,1] volume; the
default transfer functions are then taken from its percentiles.
)";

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

/** "X0,X1,Y0,Y1,Z0,Z1" in LPS mm, each low bound at most its high bound. */
DependentRenderingImageFilter::BoxType
BoxOption(const std::string & text, const char * option)
{
  const auto v = ParseNumberList(text, 6, option);
  for (int a = 0; a < 3; ++a)
  {
    if (!(v[2 * a] <= v[2 * a + 1]))
    {
      throw UserError(option, "'" + text + "': each low bound must be at most its high bound (X0,X1,Y0,Y1,Z0,Z1)");
    }
  }
  return { { v[0], v[1], v[2], v[3], v[4], v[5] } };
}

/** "x>MM", "y<MM", ... (LPS, mm; "cursor" for the cursor's coordinate): keeps the side where the
 * inequality holds, by narrowing the clip box. */
void
ClipPlaneOption(const std::string & text, const std::vector<double> & cursor,
                DependentRenderingImageFilter::BoxType & box)
{
  const char * option = "--clip-plane";
  const std::string form = "'" + text + "' is not of the form x>MM, x<MM, y>MM, ... (MM a number or 'cursor')";
  if (text.size() < 3 || (text[1] != '>' && text[1] != '<'))
  {
    throw UserError(option, form);
  }
  const char axisName = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  const int axis = axisName == 'x' ? 0 : (axisName == 'y' ? 1 : (axisName == 'z' ? 2 : -1));
  if (axis < 0)
  {
    throw UserError(option, form);
  }
  const std::string value = text.substr(2);
  double mm = 0.0;
  if (value == "cursor")
  {
    if (cursor.empty())
    {
      throw UserError(option, "'" + text + "' needs --cursor");
    }
    mm = cursor[axis];
  }
  else
  {
    mm = ParseNumberList(value, 1, option)[0];
  }
  if (text[1] == '>')
  {
    box[2 * axis] = std::max(box[2 * axis], mm);
  }
  else
  {
    box[2 * axis + 1] = std::min(box[2 * axis + 1], mm);
  }
}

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

std::vector<PiecewiseLinearTransferFunction::OpacityPoint>
OpacityOption(const std::string & text, const char * option)
{
  try
  {
    return ParseOpacityPoints(text);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError(option, e.what());
  }
}

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
ColorOption(const std::string & text, const char * option)
{
  try
  {
    return ParseColorPoints(text);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError(option, e.what());
  }
}

std::vector<PiecewiseLinearTransferFunction::ColorPoint>
GreyRamp(const std::array<double, 2> & range, double lowGrey)
{
  return { { range[0], { { lowGrey, lowGrey, lowGrey } } }, { range[1], { { 1.0, 1.0, 1.0 } } } };
}

/** "c:w:a:r:g:b,..." materials (centre, width, opacity per mm, diffuse colour). */
MaterialTransferFunction::Pointer
MaterialsOption(const std::string & text, const PhongParameters & phong)
{
  auto f = MaterialTransferFunction::New();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
  {
    std::vector<double> v;
    std::stringstream fields(item);
    std::string field;
    while (std::getline(fields, field, ':'))
    {
      char * end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (field.empty() || *end != '\0' || !std::isfinite(x))
      {
        throw UserError("--ref-materials", "'" + item + "' is not of the form c:w:a:r:g:b");
      }
      v.push_back(x);
    }
    if (v.size() != 6)
    {
      throw UserError("--ref-materials", "'" + item + "' is not of the form c:w:a:r:g:b");
    }
    MaterialTransferFunction::Material m;
    m.Center = v[0];
    m.Width = v[1];
    m.Opacity = v[2];
    for (int k = 0; k < 3; ++k)
    {
      m.Ambient[k] = phong.Ambient * v[3 + k];
      m.Diffuse[k] = phong.Diffuse * v[3 + k];
      m.Specular[k] = phong.Specular;
    }
    m.SpecularExponent = phong.Exponent;
    try
    {
      f->AddMaterial(m);
    }
    catch (const itk::ExceptionObject &)
    {
      throw UserError("--ref-materials", "'" + item + "': width must be > 0, opacity and colour in [0,1]");
    }
  }
  if (f->GetMaterials().empty())
  {
    throw UserError("--ref-materials", "no material given");
  }
  return f;
}

itk::Size<2>
ParseSize(const std::string & text)
{
  std::string t = text;
  for (char & c : t)
  {
    if (c == 'x' || c == 'X')
    {
      c = ',';
    }
  }
  std::vector<double> v;
  try
  {
    v = ParseNumberList(t, 2, "--size");
  }
  catch (const UserError &)
  {
    throw UserError("--size", "'" + text + "' is not of the form WxH");
  }
  for (double x : v)
  {
    if (!(x >= 1.0) || x > 16384.0 || std::floor(x) != x)
    {
      throw UserError("--size", "'" + text + "': width and height must be whole numbers from 1 to 16384");
    }
  }
  itk::Size<2> s;
  s[0] = static_cast<itk::SizeValueType>(v[0]);
  s[1] = static_cast<itk::SizeValueType>(v[1]);
  return s;
}

Json
GeometryJson(const VolumeType * image, const std::string & path)
{
  Json j;
  j["path"] = path;
  const auto size = image->GetLargestPossibleRegion().GetSize();
  j["size"] = { size[0], size[1], size[2] };
  j["spacing"] = { image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2] };
  j["origin"] = { image->GetOrigin()[0], image->GetOrigin()[1], image->GetOrigin()[2] };
  Json d = Json::array();
  for (int r = 0; r < 3; ++r)
  {
    d.push_back({ image->GetDirection()(r, 0), image->GetDirection()(r, 1), image->GetDirection()(r, 2) });
  }
  j["direction"] = d;
  return j;
}

std::string
SidecarPath(const std::string & picture)
{
  const auto slash = picture.find_last_of('/');
  const auto dot = picture.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
  {
    return picture + ".json";
  }
  return picture.substr(0, dot) + ".json";
}

/** Prints "rendering NN%" on stderr as the filter reports progress. */
class ProgressPrinter : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ProgressPrinter);
  using Self = ProgressPrinter;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  void
  Execute(const itk::Object * caller, const itk::EventObject & event) override
  {
    const auto * process = dynamic_cast<const itk::ProcessObject *>(caller);
    if (!process)
    {
      return;
    }
    const int percent = static_cast<int>(100.0f * process->GetProgress());
    if (itk::EndEvent().CheckEvent(&event))
    {
      std::cerr << "\rrendering 100%" << std::endl;
      return;
    }
    if (percent != m_Last)
    {
      m_Last = percent;
      std::cerr << "\rrendering " << percent << "%" << std::flush;
    }
  }

protected:
  ProgressPrinter() = default;

private:
  int m_Last{ -1 };
};
/** A volume at a world point: the nearest voxel's index and value and the trilinear value. */
Json
VolumeAtJson(const VolumeType * image, const itk::Point<double, 3> & point)
{
  Json j;
  VolumeType::IndexType index;
  const bool inside = image->TransformPhysicalPointToIndex(point, index);
  j["inside"] = inside;
  j["point_lps_mm"] = { point[0], point[1], point[2] };
  if (!inside)
  {
    j["index"] = nullptr;
    j["voxel_value"] = nullptr;
    j["value"] = nullptr;
    return j;
  }
  j["index"] = { index[0], index[1], index[2] };
  j["voxel_value"] = image->GetPixel(index);
  auto interpolator = itk::LinearInterpolateImageFunction<VolumeType, double>::New();
  interpolator->SetInputImage(image);
  const double value = interpolator->IsInsideBuffer(point) ? interpolator->Evaluate(point) : image->GetPixel(index);
  j["value"] = std::isfinite(value) ? Json(value) : Json(nullptr);
  return j;
}

Json
PickJson(const DependentRenderingImageFilter::PickResult & r, unsigned int u, unsigned int v,
         const VolumeType * reference, const VolumeType * dependent, const AffineTransformType * transform)
{
  Json j;
  j["pixel"] = { u, v };
  j["hit"] = r.Hit;
  j["terminated"] = r.Terminated;
  if (r.Terminated)
  {
    itk::Point<double, 3> p;
    for (int i = 0; i < 3; ++i)
      p[i] = r.TerminationPoint[i];
    j["termination_point_lps_mm"] = { p[0], p[1], p[2] };
    j["termination_depth_mm"] = r.DepthMm;
    j["reference"] = VolumeAtJson(reference, p);
    if (dependent)
      j["dependent"] = VolumeAtJson(dependent, transform ? transform->TransformPoint(p) : p);
  }
  else
  {
    j["termination_point_lps_mm"] = nullptr;
    j["termination_depth_mm"] = nullptr;
  }
  if (dependent)
  {
    Json visible;
    visible["samples"] = r.DependentCount;
    visible["maximum"] = r.DependentCount > 0 ? Json(r.DependentMaximum) : Json(nullptr);
    visible["mean"] = r.DependentCount > 0 ? Json(r.DependentMean) : Json(nullptr);
    j["visible_dependent"] = visible;
  }
  return j;
}
} // namespace

int
RunRender(const std::vector<std::string> & args)
{
  return RunRenderOrBench(args, nullptr);
}

namespace
{
int
RunRenderBenchOrPick(const std::vector<std::string> & args, BenchOptions * bench, PickRequest * pick);
}

int
RunRenderOrBench(const std::vector<std::string> & args, BenchOptions * bench)
{
  return RunRenderBenchOrPick(args, bench, nullptr);
}

int
RunPick(const std::vector<std::string> & args)
{
  PickRequest pick;
  return RunRenderBenchOrPick(args, nullptr, &pick);
}

namespace
{
int
RunRenderBenchOrPick(const std::vector<std::string> & args, BenchOptions * bench, PickRequest * pick)
{
  RenderOptions o;
  CLI::App app(pick ? "Print as JSON what the ray of one pixel meets: termination point, voxels, values."
                    : (bench ? "Benchmark rendering: a turntable of frames, optionally the time-vs-error table."
                             : "Render a reference and a dependent volume (dependent rendering, DESIGN.md)."),
               pick ? "depvr pick" : (bench ? "depvr bench" : "depvr render"));
  app.footer(kDefaultsHelp);
  app.add_option("--reference,-r", o.Reference, "reference volume (NIfTI, NRRD, MetaImage)")->required();
  app.add_option("--dependent,-d", o.Dependent, "dependent volume (needed except in --mode reference)");
  if (pick)
  {
    app.add_option("--pixel", pick->Pixel, "U,V: column and row of the picture (0,0 at the top left)")->required();
  }
  else if (!bench)
  {
    app.add_option("--output,-o", o.Output, "picture to write (.png; a .json sidecar goes beside it)")->required();
  }
  else
  {
    AddBenchOptions(app, *bench);
  }
  app.add_option("--mode", o.Mode,
                 "fused | reference | dependent | independent | intermix | mip | average (the last three: "
                 "comparison renderings of the dependent, in front of the wall)")
    ->capture_default_str();
  app.add_option("--fusion", o.Fusion, "hsv | weighted (fused mode)")->capture_default_str();
  app.add_option("--saturation", o.Saturation, "HSV saturation where the dependent is defined, [0,1]")
    ->capture_default_str();
  app.add_option("--weights", o.Weights, "WR,WD: weights of the reference and dependent pictures (weighted fusion)")
    ->capture_default_str();
  app.add_option("--view", o.View, "right | left | anterior | posterior | superior | inferior")->capture_default_str();
  app.add_option("--azimuth", o.Azimuth, "degrees about the superior axis, after the view")->capture_default_str();
  app.add_option("--elevation", o.Elevation, "degrees about the screen's horizontal axis, after the azimuth")
    ->capture_default_str();
  app.add_option("--zoom", o.Zoom, "magnification of the fitted frame (1e-6 to 1e6)")->capture_default_str();
  app.add_option("--size", o.Size, "picture size WxH in pixels")->capture_default_str();
  app.add_option("--step", o.Step, "sample distance along rays, mm (> 0)")->capture_default_str();
  app.add_option("--threshold", o.Threshold, "accumulated opacity at which a reference ray is opaque, (0,1]")
    ->capture_default_str();
  app.add_option("--shading", o.Shading, "on | off: Phong shading of the reference")->capture_default_str();
  app.add_option("--ambient", o.Ambient, "Phong ambient coefficient")->capture_default_str();
  app.add_option("--diffuse", o.Diffuse, "Phong diffuse coefficient")->capture_default_str();
  app.add_option("--specular", o.Specular, "Phong specular coefficient")->capture_default_str();
  app.add_option("--exponent", o.Exponent, "Phong specular exponent")->capture_default_str();
  app.add_option("--background", o.Background, "R,G,B in [0,1], behind both pictures")->capture_default_str();
  app.add_option("--threads", o.Threads, "worker threads (0: all cores)")->capture_default_str();
  app.add_option("--ref-opacity", o.RefOpacity, "reference opacity per mm, \"v:a,...\" (default: see below)");
  app.add_option("--ref-color", o.RefColor, "reference colour, \"v:r:g:b,...\" (default: see below)");
  app.add_option("--ref-materials", o.RefMaterials,
                 "reference material weight maps \"c:w:a:r:g:b,...\" (thesis 5.1.1.2), instead of --ref-opacity");
  app.add_option("--dep-opacity", o.DepOpacity, "dependent opacity per mm, \"v:a,...\" (instead of the sigmoid)");
  app.add_option("--dep-color", o.DepColor, "dependent colour, \"v:r:g:b,...\" (default: see below)");
  app.add_option("--dep-sigmoid", o.DepSigmoid, "OFFSET,SLOPE of the dependent sigmoid opacity (thesis 5.2.3)");
  app.add_option("--dep-sigmoid-max", o.DepSigmoidMax, "maximum opacity per mm of the dependent sigmoid")
    ->capture_default_str();
  app.add_option("--transform", o.Transform, "ITK transform file: reference point -> dependent point");
  if (!bench && !pick)
  {
    app.add_option("--output-reference", o.OutReference, "reference intermediate image (.png, or RGBA .nrrd/.mha)");
    app.add_option("--output-dependent", o.OutDependent, "dependent intermediate image (.png, or RGBA .nrrd/.mha)");
    app.add_option("--output-depth", o.OutDepth, "termination depth map, mm, NaN where none (.nrrd, .mha, .nii.gz)");
    app.add_option("--output-termination", o.OutTermination,
                   "termination points, 3 floats LPS mm, NaN where none (.nrrd, .mha, .nii.gz)");
  }
  app.add_option("--depth-limit", o.DepthLimit, "single-pass | two-pass (identical pictures)")->capture_default_str();
  app.add_option("--skipping", o.Skipping, "on | off: leap over transparent blocks (identical pictures)")
    ->capture_default_str();
  app.add_option("--vectorize", o.Vectorize,
                 "on | off: four samples of a ray at a time where the CPU has AVX2 (identical pictures)")
    ->capture_default_str();
  app.add_option("--scene", o.Scene, "JSON file of option names and values; the command line overrides it");
  app.add_flag("--progress", o.Progress, "report progress on stderr even when it is not a terminal");
  AddFrameOption(app, "--reference-frame", o.ReferenceFrame, "frame of a 4D reference");
  AddFrameOption(app, "--dependent-frame", o.DependentFrame, "frame of a 4D dependent (e.g. a dynamic PET)");
  app.add_option("--reference-series", o.ReferenceSeries, "DICOM series of a reference directory with several");
  app.add_option("--dependent-series", o.DependentSeries, "DICOM series of a dependent directory with several");
  app.add_option("--memory-limit", o.MemoryLimit, "largest volume read, as float (e.g. 8G, 512M)")
    ->capture_default_str();
  app.add_option("--gradient-weight", o.GradientWeight,
                 "w in [0,1]: reference' = (1-w) N(reference) + w N(|gradient|) (thesis 5.2.4; 0: off)")
    ->capture_default_str();
  app.add_option("--gradient-sigma", o.GradientSigma, "Gaussian sigma of the gradient, mm (0: central differences)")
    ->capture_default_str();
  app.add_option("--ref-window", o.RefWindow, "LOW,HIGH: window of the reference, mapped onto [0,1]");
  app.add_option("--ref-window-mode", o.RefWindowMode, "clamp | zero: values outside the window (figs 5.12/5.13)")
    ->capture_default_str();
  app.add_option("--dep-window", o.DepWindow, "LOW,HIGH: window of the dependent, mapped onto [0,1]");
  app.add_option("--dep-window-mode", o.DepWindowMode, "clamp | zero: values outside the window")
    ->capture_default_str();
  app.add_option("--clip-box", o.ClipBox, "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): keep only the inside, in both volumes");
  app.add_option("--cut-box", o.CutBox, "X0,X1,Y0,Y1,Z0,Z1 (LPS mm): remove the inside, in both volumes");
  app.add_option("--clip-plane", o.ClipPlanes,
                 "x>MM, x<MM, y>MM, ... (LPS mm, or 'cursor'): keep that side; repeatable, narrows the clip box");
  app.add_option("--search-depth", o.SearchDepth,
                 "MM: composite the dependent only from the reference surface to MM mm below it");
  app.add_option("--dep-composite", o.DepComposite,
                 "over | intermix | mip | average: how the dependent image is made (also in fused mode)")
    ->capture_default_str();
  if (!bench)
  {
    app.add_option("--cursor", o.Cursor, "X,Y,Z (LPS mm): draw the 3D cursor; dashed and dimmed where hidden");
    app.add_option("--cursor-length", o.CursorLength, "half length of the cursor lines, mm (0: 8% of the picture)")
      ->capture_default_str();
  }
  if (!bench && !pick)
  {
    app.add_flag("--with-slices", o.WithSlices,
                 "put the fused axial, coronal and sagittal slices through the cursor beside the picture");
    app.add_option("--display", o.Display, "radiological | neurological: left-right of the slices")
      ->capture_default_str();
  }

  if (!ParseArguments(app, ExpandScene(app, args)))
  {
    return kExitSuccess;
  }
  const auto startAll = Clock::now();

  // Every option is checked before any file is read or written.
  DependentRenderingEnums::Mode mode;
  DependentRenderingEnums::DepthLimit depthLimit;
  CameraEnums::View view;
  DependentRenderingEnums::DependentCompositing compositing;
  try
  {
    compositing = DependentCompositingFromString(o.DepComposite);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--dep-composite", e.what());
  }
  if (o.Mode == "intermix" || o.Mode == "mip" || o.Mode == "average")
  {
    if (compositing != DependentRenderingEnums::DependentCompositing::Over)
    {
      throw UserError("--dep-composite", "cannot be combined with --mode " + o.Mode);
    }
    compositing = DependentCompositingFromString(o.Mode);
    mode = DependentRenderingEnums::Mode::Dependent;
  }
  else
  {
    try
    {
      mode = ModeFromString(o.Mode);
    }
    catch (const std::invalid_argument & e)
    {
      throw UserError("--mode", std::string(e.what()).substr(0, std::string(e.what()).size() - 1) +
                                  ", intermix, mip or average)");
    }
  }
  std::vector<double> cursor;
  if (!o.Cursor.empty())
  {
    cursor = ParseNumberList(o.Cursor, 3, "--cursor");
    for (double c : cursor)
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
  if (o.WithSlices && o.Dependent.empty())
  {
    throw UserError("--with-slices", "needs a dependent volume");
  }
  DependentRenderingImageFilter::BoxType clipBox{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL } };
  DependentRenderingImageFilter::BoxType cutBox{ { 1, 0, 1, 0, 1, 0 } };
  if (!o.ClipBox.empty())
  {
    clipBox = BoxOption(o.ClipBox, "--clip-box");
  }
  for (const std::string & plane : o.ClipPlanes)
  {
    ClipPlaneOption(plane, cursor, clipBox);
  }
  if (!o.CutBox.empty())
  {
    cutBox = BoxOption(o.CutBox, "--cut-box");
  }
  if (bench && bench->Accuracy &&
      (!o.ClipBox.empty() || !o.CutBox.empty() || !o.ClipPlanes.empty() || !o.SearchDepth.empty() ||
       compositing != DependentRenderingEnums::DependentCompositing::Over))
  {
    // The ground truth renderer implements the optical model of DESIGN.md only.
    throw UserError("--accuracy", "cannot be combined with cutting, --search-depth or comparison modes");
  }
  double searchDepth = HUGE_VAL;
  if (!o.SearchDepth.empty())
  {
    searchDepth = ParseNumberList(o.SearchDepth, 1, "--search-depth")[0];
    if (!(searchDepth >= 0.0))
    {
      throw UserError("--search-depth", "must be a non-negative number of mm");
    }
  }
  std::vector<double> pickPixel;
  if (pick)
  {
    pickPixel = ParseNumberList(pick->Pixel, 2, "--pixel");
    for (double x : pickPixel)
    {
      if (!(x >= 0.0) || std::floor(x) != x)
      {
        throw UserError("--pixel", "'" + pick->Pixel + "': U and V must be whole numbers from 0");
      }
    }
  }
  try
  {
    depthLimit = DepthLimitFromString(o.DepthLimit);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--depth-limit", e.what());
  }
  try
  {
    view = ViewFromString(o.View);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--view", e.what());
  }
  if (o.Fusion != "hsv" && o.Fusion != "weighted")
  {
    throw UserError("--fusion", "unknown fusion '" + o.Fusion + "' (expected hsv or weighted)");
  }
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
  const itk::Size<2> size = ParseSize(o.Size);
  if (pick && (pickPixel[0] >= size[0] || pickPixel[1] >= size[1]))
  {
    throw UserError("--pixel", "'" + pick->Pixel + "' is outside the " + o.Size + " picture");
  }
  const std::vector<double> weights = ParseNumberList(o.Weights, 2, "--weights");
  if (weights[0] < 0.0 || weights[1] < 0.0)
  {
    throw UserError("--weights", "weights must be non-negative");
  }
  const std::vector<double> background = ParseNumberList(o.Background, 3, "--background");
  for (double b : background)
  {
    if (b < 0.0 || b > 1.0)
    {
      throw UserError("--background", "components must be in [0, 1]");
    }
  }
  const std::array<double, 3> bg{ { background[0], background[1], background[2] } };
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
  std::vector<double> sigmoid;
  if (!o.DepSigmoid.empty())
  {
    sigmoid = ParseNumberList(o.DepSigmoid, 2, "--dep-sigmoid");
  }
  ReadOptions referenceRead, dependentRead;
  referenceRead.MemoryLimitBytes = dependentRead.MemoryLimitBytes = ParseMemorySize(o.MemoryLimit, "--memory-limit");
  referenceRead.Frame = o.ReferenceFrame;
  dependentRead.Frame = o.DependentFrame;
  referenceRead.Series = o.ReferenceSeries;
  dependentRead.Series = o.DependentSeries;
  if (!(o.GradientWeight >= 0.0 && o.GradientWeight <= 1.0))
  {
    throw UserError("--gradient-weight", "must be in [0, 1]");
  }
  if (!(o.GradientSigma >= 0.0) || !std::isfinite(o.GradientSigma))
  {
    throw UserError("--gradient-sigma", "must be a non-negative number of mm");
  }
  std::vector<double> refWindow, depWindow;
  WindowLevelEnums::Mode refWindowMode, depWindowMode;
  try
  {
    refWindowMode = WindowLevelModeFromString(o.RefWindowMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--ref-window-mode", e.what());
  }
  try
  {
    depWindowMode = WindowLevelModeFromString(o.DepWindowMode);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--dep-window-mode", e.what());
  }
  if (!o.RefWindow.empty())
  {
    refWindow = ParseNumberList(o.RefWindow, 2, "--ref-window");
    if (!(refWindow[1] > refWindow[0]))
      throw UserError("--ref-window", "LOW must be below HIGH");
  }
  if (!o.DepWindow.empty())
  {
    depWindow = ParseNumberList(o.DepWindow, 2, "--dep-window");
    if (!(depWindow[1] > depWindow[0]))
      throw UserError("--dep-window", "LOW must be below HIGH");
  }
  const bool needDependent = mode != DependentRenderingEnums::Mode::Reference;
  if (needDependent && o.Dependent.empty())
  {
    throw UserError("--dependent", "mode " + o.Mode + " needs a dependent volume");
  }
  PhongParameters phong;
  phong.Ambient = o.Ambient;
  phong.Diffuse = o.Diffuse;
  phong.Specular = o.Specular;
  phong.Exponent = o.Exponent;
  // Parse transfer-function texts now, so their errors come before the inputs are read.
  std::vector<PiecewiseLinearTransferFunction::OpacityPoint> refOpacity, depOpacity;
  std::vector<PiecewiseLinearTransferFunction::ColorPoint> refColor, depColor;
  if (!o.RefOpacity.empty())
    refOpacity = OpacityOption(o.RefOpacity, "--ref-opacity");
  if (!o.RefColor.empty())
    refColor = ColorOption(o.RefColor, "--ref-color");
  if (!o.DepOpacity.empty())
    depOpacity = OpacityOption(o.DepOpacity, "--dep-opacity");
  if (!o.DepColor.empty())
    depColor = ColorOption(o.DepColor, "--dep-color");
  MaterialTransferFunction::Pointer materials;
  if (!o.RefMaterials.empty())
    materials = MaterialsOption(o.RefMaterials, phong);

  std::vector<std::pair<std::string, std::string>> outputs;
  if (bench)
  {
    CheckBenchOptions(*bench);
    for (const auto & out : { std::make_pair("--json", &bench->Json), std::make_pair("--accuracy-csv", &bench->AccuracyCsv),
                              std::make_pair("--accuracy-plot", &bench->AccuracyPlot),
                              std::make_pair("--vtk-picture", &bench->VtkPicture) })
    {
      if (!out.second->empty())
        outputs.emplace_back(out.first, *out.second);
    }
  }
  else if (!pick)
  {
    CheckOutputPath(o.Output, "--output", true, false);
    outputs.emplace_back("--output", o.Output);
  }
  if (!o.OutReference.empty())
  {
    CheckOutputPath(o.OutReference, "--output-reference", true, true);
    if (IsNiftiPath(o.OutReference))
      // Float RGBA has no NIfTI type: ITK wrote RGBA32 (four bytes) with float data.
      throw UserError("--output-reference", "'" + o.OutReference + "': float RGBA is written as .png, .nrrd or .mha (NIfTI has no such type)");
    outputs.emplace_back("--output-reference", o.OutReference);
  }
  if (!o.OutDependent.empty())
  {
    if (mode == DependentRenderingEnums::Mode::Reference)
      // It would be written blank and labelled as a dependent image.
      throw UserError("--output-dependent", "--mode reference makes no dependent image");
    CheckOutputPath(o.OutDependent, "--output-dependent", true, true);
    if (IsNiftiPath(o.OutDependent))
      // Float RGBA has no NIfTI type: ITK wrote RGBA32 (four bytes) with float data.
      throw UserError("--output-dependent", "'" + o.OutDependent + "': float RGBA is written as .png, .nrrd or .mha (NIfTI has no such type)");
    outputs.emplace_back("--output-dependent", o.OutDependent);
  }
  if (!o.OutDepth.empty())
  {
    CheckOutputPath(o.OutDepth, "--output-depth", false, true);
    outputs.emplace_back("--output-depth", o.OutDepth);
  }
  if (!o.OutTermination.empty())
  {
    CheckOutputPath(o.OutTermination, "--output-termination", false, true);
    outputs.emplace_back("--output-termination", o.OutTermination);
  }
  {
    std::vector<NamedOutput> files;
    for (const auto & out : outputs)
    {
      files.push_back({ out.first, out.second });
      const bool benchFile = out.first.rfind("--output", 0) != 0; // the bench's files have no sidecar
      if (IsPicturePath(out.second) && !benchFile)
        files.push_back({ out.first + " sidecar", SidecarPath(out.second) });
    }
    CheckDistinctOutputs(files, { o.Reference, o.Dependent, o.Transform, o.Scene });
  }

  const unsigned int threads = o.Threads > 0 ? o.Threads : std::max(1u, std::thread::hardware_concurrency());
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);

  const auto startRead = Clock::now();
  VolumeType::Pointer reference = ReadVolume(o.Reference, referenceRead);
  VolumeType::Pointer dependent;
  if (!o.Dependent.empty())
  {
    dependent = ReadVolume(o.Dependent, dependentRead);
  }
  // A volume one voxel thick has a domain of no thickness (DESIGN.md: the box of voxel centres):
  // rays cross it over no path, so it renders as nothing. Not an error (the filter is defined
  // there), but a user with a single slice should hear why the picture is empty.
  for (const auto & in : { std::make_pair(&o.Reference, reference.GetPointer()),
                           std::make_pair(&o.Dependent, dependent.GetPointer()) })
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
    if (!refWindow.empty())
      windowed = ApplyWindowLevel(reference, refWindow[0], refWindow[1], refWindowMode);
    if (o.GradientWeight > 0.0)
    {
      auto weighting = GradientWeightingImageFilter::New();
      weighting->SetReferenceImage(reference);
      if (windowed)
        weighting->SetValueImage(windowed);
      weighting->SetWeight(o.GradientWeight);
      weighting->SetSigmaMm(o.GradientSigma);
      weighting->Update();
      windowed = weighting->GetOutput();
      windowed->DisconnectPipeline();
    }
    if (windowed)
      reference = windowed;
    if (dependent && !depWindow.empty())
      dependent = ApplyWindowLevel(dependent, depWindow[0], depWindow[1], depWindowMode);
  }
  AffineTransformType::ConstPointer transform;
  if (!o.Transform.empty())
  {
    transform = ReadAffineTransform(o.Transform);
  }
  const double readMs = Since(startRead);
  {
    // The longest ray is the reference domain's diagonal.
    const auto corners = DependentRenderingImageFilter::DomainCorners(reference);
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

  // Transfer functions: the user's, or defaults from the data.
  TransferFunction::Pointer refFunction;
  Json tfJson;
  {
    const auto p = NonZeroPercentiles(reference, { kColorLowPercentile, kRefOpacityLowPercentile,
                                                   kRefOpacityHighPercentile, kColorHighPercentile });
    if (materials)
    {
      refFunction = materials;
      tfJson["reference_materials"] = o.RefMaterials;
    }
    else
    {
      auto f = PiecewiseLinearTransferFunction::New();
      if (refOpacity.empty())
      {
        const auto range = DefaultRampRange(reference, p[1], p[2], 1e-6 * std::max(1.0, std::abs(p[1])));
        refOpacity = { { range[0], 0.0 }, { range[1], kRefOpacityDefault } };
      }
      f->SetOpacityPoints(refOpacity);
      f->SetColorPoints(refColor.empty() ? GreyRamp(DefaultRampRange(reference, p[0], p[3], 1.0), 0.3) : refColor);
      refFunction = f;
      tfJson["reference_opacity"] = Describe(*f, true);
      tfJson["reference_color"] = Describe(*f, false);
    }
  }
  TransferFunction::Pointer depFunction;
  if (dependent)
  {
    const auto p = NonZeroPercentiles(dependent, { kColorLowPercentile, 50.0, kDepSigmoidOffsetPercentile, 95.0,
                                                   kColorHighPercentile });
    const auto colors = depColor.empty() ? GreyRamp(DefaultRampRange(dependent, p[0], p[4], 1.0), 0.0) : depColor;
    if (!depOpacity.empty())
    {
      auto f = PiecewiseLinearTransferFunction::New();
      f->SetOpacityPoints(depOpacity);
      f->SetColorPoints(colors);
      depFunction = f;
      tfJson["dependent_opacity"] = Describe(*f, true);
    }
    else
    {
      auto f = SigmoidTransferFunction::New();
      double offset = p[2], slope = 0.0;
      if (!sigmoid.empty())
      {
        offset = sigmoid[0];
        slope = sigmoid[1];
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
      depFunction = f;
      tfJson["dependent_sigmoid"] = { { "offset", offset }, { "slope", slope }, { "maximum", o.DepSigmoidMax } };
    }
    auto c = PiecewiseLinearTransferFunction::New();
    c->SetColorPoints(colors);
    tfJson["dependent_color"] = Describe(*c, false);
  }

  auto camera = Camera::New();
  camera->SetView(view);
  camera->SetAzimuth(o.Azimuth);
  camera->SetElevation(o.Elevation);
  camera->SetZoom(o.Zoom);

  auto renderer = DependentRenderingImageFilter::New();
  renderer->SetReferenceImage(reference);
  if (dependent && needDependent)
  {
    renderer->SetDependentImage(dependent);
  }
  renderer->SetTransform(transform);
  renderer->SetCamera(camera);
  renderer->SetReferenceTransferFunction(refFunction);
  renderer->SetDependentTransferFunction(depFunction);
  renderer->SetSize(size);
  renderer->SetStep(o.Step);
  renderer->SetThreshold(o.Threshold);
  renderer->SetShading(o.Shading == "on");
  renderer->SetPhong(phong);
  renderer->SetMode(mode);
  renderer->SetDepthLimit(depthLimit);
  renderer->SetEmptySpaceSkipping(o.Skipping == "on");
  renderer->SetVectorized(o.Vectorize == "on");
  renderer->SetReferenceColorRequired(!o.OutReference.empty());
  renderer->SetClipBox(clipBox);
  renderer->SetCutBox(cutBox);
  renderer->SetSearchDepth(searchDepth);
  renderer->SetDependentCompositing(compositing);
  // More work units than threads balance rays of unequal length (ITK caps them at 128 in all):
  // with 32 per thread two threads wait for 0.6% of their time in a 512x512 frame's pass, with 16
  // for 1.0%, with 8 pieces in all 4.5%. One thread takes one piece (ITK's pool runs the first
  // piece on the calling thread, beside the others).
  renderer->SetNumberOfWorkUnits(
    threads == 1 ? 1u : std::min<unsigned int>(threads * 32, static_cast<unsigned int>(size[1])));
  if (ProgressWanted(o.Progress))
  {
    auto printer = ProgressPrinter::New();
    renderer->AddObserver(itk::ProgressEvent(), printer);
    renderer->AddObserver(itk::EndEvent(), printer);
  }
  // The picture of the mode from the two intermediate images: also what the bench compares.
  auto makePicture = [&](const RGBAImageType * referenceImage,
                         const RGBAImageType * dependentImage) -> RGBImageType::Pointer {
    if (mode == DependentRenderingEnums::Mode::Fused)
    {
      if (o.Fusion == "hsv")
      {
        auto fusion = HSVFusionImageFilter::New();
        fusion->SetReferenceImage(referenceImage);
        fusion->SetDependentImage(dependentImage);
        fusion->SetSaturation(o.Saturation);
        fusion->SetBackground(bg);
        fusion->Update();
        return fusion->GetOutput();
      }
      else
      {
        auto fusion = WeightedFusionImageFilter::New();
        fusion->SetReferenceImage(referenceImage);
        fusion->SetDependentImage(dependentImage);
        fusion->SetReferenceWeight(weights[0]);
        fusion->SetDependentWeight(weights[1]);
        fusion->SetBackground(bg);
        fusion->Update();
        return fusion->GetOutput();
      }
    }
    else if (mode == DependentRenderingEnums::Mode::Reference)
    {
      return CompositeOverBackground(referenceImage, bg);
    }
    else
    {
      return CompositeOverBackground(dependentImage, bg);
    }
  };
  if (bench)
  {
    BenchContext context{ renderer, camera, reference, dependent, transform, refFunction, depFunction,
                          makePicture, threads, Since(startRead) };
    return RunBenchLoop(context, *bench);
  }
  if (pick)
  {
    const auto u = static_cast<unsigned int>(pickPixel[0]), v = static_cast<unsigned int>(pickPixel[1]);
    const auto result = renderer->Pick(u, v);
    std::cout << PickJson(result, u, v, reference, needDependent ? dependent.GetPointer() : nullptr, transform)
                   .dump(2)
              << std::endl;
    return kExitSuccess;
  }
  const auto startRender = Clock::now();
  renderer->Update();
  const double renderMs = Since(startRender);

  const auto startFusion = Clock::now();
  RGBImageType::Pointer picture = makePicture(renderer->GetReferenceOutput(), renderer->GetDependentOutput());
  CursorPixels cursorPixels;
  CursorStyle cursorStyle;
  if (o.WithSlices && cursor.empty())
  {
    const auto box = DomainBox(reference); // the shared cursor defaults to the domain's centre
    cursor = { 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.5 * (box[4] + box[5]) };
  }
  if (!cursor.empty())
  {
    const CameraFrame & f = renderer->GetCameraFrame();
    cursorStyle.HalfLengthMm =
      o.CursorLength > 0.0 ? o.CursorLength : kCursorLengthFraction * f.PixelSpacing * static_cast<double>(f.Width);
    cursorPixels = DrawCursor(picture, f, renderer->GetTerminationPointOutput(), { { cursor[0], cursor[1], cursor[2] } },
                              cursorStyle);
  }
  const double fusionMs = Since(startFusion);

  // The sidecar: everything needed to reproduce and interpret the picture.
  const CameraFrame & frame = renderer->GetCameraFrame();
  Json sidecar;
  sidecar["depvr_version"] = DEPVR_VERSION;
  sidecar["command"] = "render";
  sidecar["inputs"]["reference"] = GeometryJson(reference, o.Reference);
  if (dependent)
    sidecar["inputs"]["dependent"] = GeometryJson(dependent, o.Dependent);
  sidecar["inputs"]["transform"] = o.Transform.empty() ? Json(nullptr) : Json(o.Transform);
  sidecar["inputs"]["scene"] = o.Scene.empty() ? Json(nullptr) : Json(o.Scene);
  Json & p = sidecar["parameters"];
  p["mode"] = o.Mode;
  p["fusion"] = o.Fusion;
  p["saturation"] = o.Saturation;
  p["weights"] = weights;
  p["size"] = { size[0], size[1] };
  p["step_mm"] = o.Step;
  p["threshold"] = o.Threshold;
  p["shading"] = o.Shading;
  p["phong"] = { { "ambient", o.Ambient }, { "diffuse", o.Diffuse }, { "specular", o.Specular },
                 { "exponent", o.Exponent } };
  p["background"] = background;
  p["threads"] = threads;
  p["depth_limit"] = o.DepthLimit;
  // What ran (the filter decides): --depth-limit is a request.
  p["traversal"] = mode == DependentRenderingEnums::Mode::Reference
                     ? "reference only"
                     : (renderer->GetUsedSinglePass() ? "single-pass" : "two-pass");
  p["skipping"] = o.Skipping;
  p["vectorize"] = o.Vectorize;
  p["vectorized"] = renderer->GetUsedVectorized(); // what ran (AVX2, and a traversal that batches)
  p["transfer_functions"] = tfJson;
  {
    auto bound = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
    Json clip = Json::array(), cut = Json::array();
    for (int a = 0; a < 6; ++a)
    {
      clip.push_back(bound(clipBox[a]));
      cut.push_back(cutBox[a]);
    }
    p["clip_box_lps_mm"] = clip; // null: unbounded
    p["cut_box_lps_mm"] = o.CutBox.empty() ? Json(nullptr) : cut;
    p["search_depth_mm"] = o.SearchDepth.empty() ? Json(nullptr) : Json(searchDepth);
    p["dependent_compositing"] = ToString(compositing);
    if (!cursor.empty())
    {
      p["cursor"] = { { "lps_mm", cursor },
                      { "half_length_mm", cursorStyle.HalfLengthMm },
                      { "visible_pixels", cursorPixels.Visible },
                      { "hidden_pixels", cursorPixels.Hidden } };
    }
  }
  p["preprocessing"] = { { "gradient_weight", o.GradientWeight },
                         { "gradient_sigma_mm", o.GradientSigma },
                         { "ref_window", refWindow.empty() ? Json(nullptr) : Json(refWindow) },
                         { "ref_window_mode", o.RefWindowMode },
                         { "dep_window", depWindow.empty() ? Json(nullptr) : Json(depWindow) },
                         { "dep_window_mode", o.DepWindowMode },
                         { "reference_frame", o.ReferenceFrame },
                         { "dependent_frame", o.DependentFrame } };
  Json & cam = sidecar["camera"];
  cam["projection"] = "orthographic";
  cam["view"] = o.View;
  cam["azimuth_deg"] = o.Azimuth;
  cam["elevation_deg"] = o.Elevation;
  cam["zoom"] = o.Zoom;
  cam["direction"] = frame.Direction;
  cam["up"] = frame.Up;
  cam["right"] = frame.Right;
  cam["center_lps_mm"] = frame.Center;
  cam["pixel_spacing_mm"] = frame.PixelSpacing;
  sidecar["samples"] = { { "reference", renderer->GetReferenceSampleCount() },
                         { "dependent", renderer->GetDependentSampleCount() } };

  AtomicOutputs files;
  const auto startWrite = Clock::now();
  auto writeIntermediate = [&](RGBAImageType * image, const std::string & path) {
    if (IsPicturePath(path))
    {
      files.Write(ToPicture(CompositeOverBackground(image, bg)), path);
    }
    else
    {
      files.Write(image, path);
    }
  };
  if (o.WithSlices)
  {
    // The slices show the volumes as rendered (after any window or gradient weighting).
    SlicePanelOptions so;
    so.Cursor = { { cursor[0], cursor[1], cursor[2] } };
    so.Radiological = o.Display == "radiological";
    so.Saturation = o.Saturation;
    Json info;
    files.Write(SideBySide(ToPicture(picture), SlicePanel(reference, dependent, transform, so, info)), o.Output);
    sidecar["parameters"]["slices"] = info;
  }
  else
  {
    files.Write(ToPicture(picture), o.Output);
  }
  if (!o.OutReference.empty())
    writeIntermediate(renderer->GetReferenceOutput(), o.OutReference);
  if (!o.OutDependent.empty())
    writeIntermediate(renderer->GetDependentOutput(), o.OutDependent);
  if (!o.OutDepth.empty())
    files.Write(renderer->GetTerminationDepthOutput(), o.OutDepth);
  if (!o.OutTermination.empty())
    files.Write(renderer->GetTerminationPointOutput(), o.OutTermination);
  const double writeMs = Since(startWrite);
  sidecar["timings_ms"] = { { "read", readMs },
                            { "precompute", renderer->GetPrecomputeMilliseconds() },
                            { "render", renderMs },
                            { "reference_pass", renderer->GetReferencePassMilliseconds() },
                            { "dependent_pass", renderer->GetDependentPassMilliseconds() },
                            { "fusion", fusionMs },
                            { "write", writeMs },
                            { "total", Since(startAll) } };
  Json outputsJson;
  for (const auto & out : outputs)
    outputsJson[out.first.substr(2)] = out.second;
  sidecar["outputs"] = outputsJson;
  for (const auto & out : outputs)
  {
    if (IsPicturePath(out.second))
    {
      Json s = sidecar;
      s["picture"] = out.second;
      s["picture_kind"] = out.first == "--output" ? o.Mode : out.first.substr(9);
      files.WriteText(s.dump(2) + "\n", SidecarPath(out.second));
    }
  }
  files.Commit();
  return kExitSuccess;
}
} // namespace

} // namespace depvr
