#include "depvrBench.h"

#include "depvrCommands.h"
#include "depvrGroundTruthRenderer.h"
#include "depvrPictures.h"
#include "depvrPlot.h"
#include "depvrToleranceSettings.h"
#ifdef DEPVR_WITH_VTK
#  include "depvrVTKReferenceRenderer.h"
#endif
#include "nlohmann/json.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <sys/resource.h>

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

double
Median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double
PeakRssMegabytes()
{
  struct rusage usage;
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0; // kB on Linux
}

/** Root-mean-square and maximum of absolute differences. */
struct Error
{
  double Rmse = 0.0;
  double Max = 0.0;
};

struct ErrorAccumulator
{
  double Sum = 0.0;
  double Max = 0.0;
  std::size_t Count = 0;
  void
  Add(double a, double b)
  {
    const double d = std::abs(a - b);
    Sum += d * d;
    Max = std::max(Max, d);
    ++Count;
  }
  Error
  Result() const
  {
    return { Count ? std::sqrt(Sum / static_cast<double>(Count)) : 0.0, Max };
  }
};

/** The ground truth's intermediate images as the renderer's image types, for the fusion. */
void
ToImages(const std::vector<GroundTruthRenderer::Pixel> & pixels, const RGBAImageType * like,
         RGBAImageType::Pointer & reference, RGBAImageType::Pointer & dependent)
{
  reference = RGBAImageType::New();
  dependent = RGBAImageType::New();
  for (auto & image : { reference, dependent })
  {
    image->CopyInformation(like);
    image->SetRegions(like->GetLargestPossibleRegion());
    image->Allocate();
  }
  for (std::size_t i = 0; i < pixels.size(); ++i)
  {
    for (int k = 0; k < 4; ++k)
    {
      reference->GetBufferPointer()[i][k] = static_cast<float>(pixels[i].Reference[k]);
      dependent->GetBufferPointer()[i][k] = static_cast<float>(pixels[i].Dependent[k]);
    }
  }
}

struct Truth
{
  double Step = 0.0;
  double Change = 0.0; // fused-picture RMSE between this step and twice it
  std::vector<GroundTruthRenderer::Pixel> Pixels;
  RGBImageType::Pointer Picture;
};

struct Row
{
  std::string Renderer = "depvr";
  double Step = 0.0;
  double Threshold = 0.0;
  bool Skipping = false;
  double Milliseconds = 0.0;
  uint64_t Samples = 0;
  Error Fused, Reference, Dependent;
  Error ReferencePicture; // RGB of the reference picture over black: comparable with VTK
  double DepthError = 0.0; // mean |depth - truth| over pixels where both terminate, mm
  std::size_t DepthMismatches = 0;
};

Error
PictureError(const RGBImageType * a, const RGBImageType * b)
{
  ErrorAccumulator acc;
  const std::size_t n = a->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      acc.Add(a->GetBufferPointer()[i][k], b->GetBufferPointer()[i][k]);
  return acc.Result();
}

void
WriteCsv(const std::vector<Row> & rows, const Truth & truth, const std::string & path)
{
  std::ostringstream s;
  s << "renderer,step_mm,threshold,skipping,ms_per_frame,samples,fused_rmse,fused_max,reference_rmse,reference_max,"
       "dependent_rmse,dependent_max,depth_mean_abs_mm,depth_mismatches,reference_picture_rmse,truth_step_mm,"
       "truth_change\n";
  s << std::setprecision(6);
  for (const Row & r : rows)
  {
    s << r.Renderer << ',' << r.Step << ',' << r.Threshold << ',' << (r.Skipping ? "on" : "off") << ','
      << r.Milliseconds << ',' << r.Samples << ',' << r.Fused.Rmse << ',' << r.Fused.Max << ',' << r.Reference.Rmse
      << ',' << r.Reference.Max << ',' << r.Dependent.Rmse << ',' << r.Dependent.Max << ',' << r.DepthError << ','
      << r.DepthMismatches << ',' << r.ReferencePicture.Rmse << ',' << truth.Step << ',' << truth.Change << '\n';
  }
  AtomicOutputs files;
  files.WriteText(s.str(), path);
  files.Commit();
}

void WritePlot(const std::vector<Row> & rows, const std::string & path);

/** The reference premultiplied RGB (the picture over black) of the renderer or the truth. */
Error
ReferencePictureError(const float * rgba, const std::vector<GroundTruthRenderer::Pixel> & truth)
{
  ErrorAccumulator acc;
  for (std::size_t p = 0; p < truth.size(); ++p)
    for (int k = 0; k < 3; ++k)
      acc.Add(rgba[4 * p + k], truth[p].Reference[k]);
  return acc.Result();
}

/** The reference transfer function as VTK's comparison needs it: piecewise linear. */
const PiecewiseLinearTransferFunction &
PiecewiseForVTK(const TransferFunction * f)
{
  const auto * piecewise = dynamic_cast<const PiecewiseLinearTransferFunction *>(f);
  if (!piecewise)
    throw UserError("--vtk", "VTK's comparison needs a piecewise-linear reference transfer function");
  return *piecewise;
}

/** The accuracy table's picture size from --accuracy-size (WxH, checked by CheckBenchOptions). */
DependentRenderingImageFilter::SizeType
ParseAccuracySize(const std::string & text)
{
  std::string sizeText = text;
  std::replace(sizeText.begin(), sizeText.end(), 'x', ' ');
  std::istringstream sizeStream(sizeText);
  DependentRenderingImageFilter::SizeType size;
  sizeStream >> size[0] >> size[1];
  return size;
}

/** The depvr rows of the table and what each rendered, kept to be scored once the truth is known. */
struct Measurements
{
  std::vector<Row> Rows;
  std::vector<RGBImageType::Pointer> Pictures;
  std::vector<std::vector<float>> References, Dependents, Depths; // RGBA, RGBA, one depth per pixel
};

/** Times and keeps a render for every step x threshold x skipping; errors are filled in later. */
Measurements
MeasureRows(BenchContext & c, const BenchOptions & options, const std::vector<double> & steps,
            const std::vector<double> & thresholds)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  Measurements m;
  for (double step : steps)
    for (double threshold : thresholds)
      for (bool skipping : { true, false })
      {
        renderer->SetStep(step);
        renderer->SetThreshold(threshold);
        renderer->SetEmptySpaceSkipping(skipping);
        std::vector<double> times;
        for (unsigned int r = 0; r < std::max(1u, options.AccuracyRepeats); ++r)
        {
          renderer->Modified();
          const auto t = Clock::now();
          renderer->Update();
          times.push_back(Since(t));
        }
        Row row;
        row.Step = step;
        row.Threshold = threshold;
        row.Skipping = skipping;
        row.Milliseconds = Median(times);
        row.Samples = renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount();
        m.Rows.push_back(row);
        m.Pictures.push_back(c.Picture(renderer->GetReferenceOutput(), renderer->GetDependentOutput()));
        const std::size_t n = renderer->GetReferenceOutput()->GetBufferedRegion().GetNumberOfPixels();
        const float * rp = &renderer->GetReferenceOutput()->GetBufferPointer()[0][0];
        const float * dp = &renderer->GetDependentOutput()->GetBufferPointer()[0][0];
        m.References.emplace_back(rp, rp + 4 * n);
        m.Dependents.emplace_back(dp, dp + 4 * n);
        const float * zp = renderer->GetTerminationDepthOutput()->GetBufferPointer();
        m.Depths.emplace_back(zp, zp + n);
      }
  return m;
}

/** The ground truth of the table's view at one step and threshold, with its fused picture. */
Truth
ComputeTruth(BenchContext & c, const CameraFrame & frame, double step, double threshold)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const bool limited = renderer->GetMode() == DependentRenderingEnums::Mode::Fused ||
                       renderer->GetMode() == DependentRenderingEnums::Mode::Dependent;
  GroundTruthRenderer::Settings s;
  s.Step = step;
  s.Threshold = threshold;
  s.Shading = renderer->GetShading();
  s.DepthLimit = limited;
  s.EarlyTermination = false;
  s.Phong = renderer->GetPhong();
  const bool withDependent = renderer->GetMode() != DependentRenderingEnums::Mode::Reference;
  GroundTruthRenderer truth(c.Reference, withDependent ? c.Dependent.GetPointer() : nullptr,
                            c.ReferenceFunction, withDependent ? c.DependentFunction.GetPointer() : nullptr,
                            frame, s, c.Transform);
  Truth t;
  t.Step = step;
  const auto start = Clock::now();
  t.Pixels = truth.RenderAll();
  RGBAImageType::Pointer ref, dep;
  ToImages(t.Pixels, renderer->GetReferenceOutput(), ref, dep);
  t.Picture = c.Picture(ref, dep);
  std::cerr << "depvr bench: ground truth (threshold " << threshold << ") at step " << step << " mm in "
            << static_cast<int>(Since(start)) << " ms" << std::endl;
  return t;
}

/** Fills in the errors of the rows `which` against the truth. */
void
Score(Measurements & m, const Truth & truth, const std::vector<std::size_t> & which)
{
  for (std::size_t i : which)
  {
    Row & row = m.Rows[i];
    row.Fused = PictureError(m.Pictures[i], truth.Picture);
    ErrorAccumulator r, d;
    double depthSum = 0.0;
    std::size_t depthCount = 0;
    row.DepthMismatches = 0;
    for (std::size_t p = 0; p < truth.Pixels.size(); ++p)
    {
      for (int k = 0; k < 4; ++k)
      {
        r.Add(m.References[i][4 * p + k], truth.Pixels[p].Reference[k]);
        d.Add(m.Dependents[i][4 * p + k], truth.Pixels[p].Dependent[k]);
      }
      const double z = m.Depths[i][p], zt = truth.Pixels[p].Depth;
      if (std::isnan(z) != std::isnan(zt))
        ++row.DepthMismatches;
      else if (!std::isnan(z))
      {
        depthSum += std::abs(z - zt);
        ++depthCount;
      }
    }
    row.Reference = r.Result();
    row.Dependent = d.Result();
    row.ReferencePicture = ReferencePictureError(m.References[i].data(), truth.Pixels);
    row.DepthError = depthCount ? depthSum / static_cast<double>(depthCount) : 0.0;
  }
}

/** The converged ground truth of each threshold, in the order of `thresholds`; scores the rows. */
std::vector<Truth>
RefineTruths(BenchContext & c, const BenchOptions & options, const CameraFrame & frame,
             const std::vector<double> & thresholds, Measurements & m)
{
  // Ground truth at 1/16 mm, halved until halving changes the fused picture by less than a tenth
  // of the smallest error in the table (or --truth-min-step is reached).
  //
  // One ground truth per threshold: the threshold places the wall, part of the model; what the
  // truth omits is early termination (the reference ray runs to the end of the domain).
  std::vector<Truth> truths;
  for (double threshold : thresholds)
  {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < m.Rows.size(); ++i)
      if (m.Rows[i].Threshold == threshold)
        mine.push_back(i);
    Truth previous = ComputeTruth(c, frame, 1.0 / 16.0, threshold);
    Truth current = ComputeTruth(c, frame, 1.0 / 32.0, threshold);
    for (;;)
    {
      current.Change = PictureError(previous.Picture, current.Picture).Rmse;
      Score(m, current, mine);
      double smallest = HUGE_VAL;
      for (std::size_t i : mine)
        if (m.Rows[i].Fused.Rmse > 0.0)
          smallest = std::min(smallest, m.Rows[i].Fused.Rmse);
      if (current.Change < smallest / 10.0 || current.Step <= options.TruthMinimumStep + 1e-12)
        break;
      previous = std::move(current);
      current = ComputeTruth(c, frame, previous.Step / 2.0, threshold);
    }
    truths.push_back(std::move(current));
  }
  return truths;
}

#ifdef DEPVR_WITH_VTK
/** VTK's rows: its reference picture at each step against the first threshold's truth. */
void
AddVTKRows(BenchContext & c, const BenchOptions & options, const CameraFrame & frame,
           const std::vector<double> & steps, const Truth & truth, std::vector<Row> & rows)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const auto * piecewise = &PiecewiseForVTK(c.ReferenceFunction);
  for (double step : steps)
  {
    const VTKRenderResult v =
      RenderReferenceWithVTK(c.Reference, *piecewise, frame, step, renderer->GetShading(),
                             renderer->GetPhong(), c.Threads, std::max(1u, options.AccuracyRepeats));
    Row row;
    row.Renderer = "vtk";
    row.Step = step;
    row.Threshold = std::nan("");
    row.Milliseconds = Median(v.Milliseconds);
    ErrorAccumulator acc;
    for (std::size_t p = 0; p < truth.Pixels.size(); ++p)
      for (int k = 0; k < 3; ++k)
        acc.Add(v.Picture->GetBufferPointer()[p][k], truth.Pixels[p].Reference[k]);
    row.ReferencePicture = acc.Result();
    row.Fused = row.Reference = row.Dependent = { std::nan(""), std::nan("") };
    row.DepthError = std::nan("");
    rows.push_back(row);
  }
}
#endif

/** The one truth the header and the CSV state for the whole table: the first threshold's, given
 * the finest step reached and the largest change on halving over all the thresholds. */
const Truth &
SummarizeTruths(std::vector<Truth> & truths)
{
  Truth & current = truths.front();
  double finestStep = HUGE_VAL, largestChange = 0.0;
  for (const Truth & t : truths)
  {
    finestStep = std::min(finestStep, t.Step);
    largestChange = std::max(largestChange, t.Change);
  }
  current.Step = finestStep;
  current.Change = largestChange;
  return current;
}

/** The time-vs-error table on stdout. */
void
PrintTable(const std::vector<Row> & rows, const Truth & current,
           const DependentRenderingImageFilter::SizeType & size)
{
  std::cout << std::defaultfloat << std::setprecision(6) << "\ntime vs error (" << size[0] << "x" << size[1]
            << ", ground truth step <= " << current.Step
            << " mm, fused change on halving <= " << current.Change << ")\n";
  std::cout << "renderer  step  thresh  skip  ms/frame   samples   fused_rmse fused_max  ref_rmse   dep_rmse"
               "   depth_mm  refpic_rmse\n";
  for (const Row & r : rows)
  {
    std::cout << std::defaultfloat << std::setprecision(4) << std::left << std::setw(9) << r.Renderer
              << std::right << std::setw(6) << r.Step << std::setw(7) << r.Threshold << std::setw(6)
              << (r.Skipping ? "on" : "off") << std::setw(10) << std::fixed
              << std::setprecision(2) << r.Milliseconds << std::setw(11) << r.Samples << std::scientific
              << std::setprecision(3) << std::setw(11) << r.Fused.Rmse << std::setw(11) << r.Fused.Max
              << std::setw(11) << r.Reference.Rmse << std::setw(11) << r.Dependent.Rmse << std::fixed
              << std::setprecision(3) << std::setw(9) << r.DepthError << std::scientific << std::setw(12)
              << r.ReferencePicture.Rmse << std::defaultfloat << std::setprecision(6) << '\n';
  }
}

/** The table as the "accuracy" member of the bench's JSON. */
Json
TableJson(const std::vector<Row> & rows, const Truth & current,
          const DependentRenderingImageFilter::SizeType & size)
{
  Json j = Json::array();
  for (const Row & r : rows)
  {
    j.push_back({ { "renderer", r.Renderer },       { "step_mm", r.Step },
                  { "threshold", r.Threshold },     { "skipping", r.Skipping },
                  { "ms_per_frame", r.Milliseconds }, { "samples", r.Samples },
                  { "fused_rmse", r.Fused.Rmse },   { "fused_max", r.Fused.Max },
                  { "reference_rmse", r.Reference.Rmse }, { "dependent_rmse", r.Dependent.Rmse },
                  { "depth_mean_abs_mm", r.DepthError },  { "depth_mismatches", r.DepthMismatches },
                  { "reference_picture_rmse", r.ReferencePicture.Rmse } });
  }
  return { { "size", { size[0], size[1] } },
           { "truth_step_mm", current.Step },
           { "truth_change", current.Change },
           { "rows", j } };
}

/** One row of the tolerance table: a fixed step, or the settings --tolerance E chose. */
struct ToleranceRow
{
  double Tolerance = 0.0; // 0: a fixed step
  ToleranceSettings Settings;
  double Milliseconds = 0.0;
  double ChoiceMilliseconds = 0.0; // finding the step (once per view and settings)
  uint64_t Samples = 0;
  GreyError Error;
};

/** The model's ground truth (early termination at the renderer's threshold, as DESIGN.md's rays
 * stop), from 1/16 mm halved until the fused picture changes by less than `change` grey levels
 * (RMSE) or --truth-min-step is reached. */
Truth
ModelTruth(BenchContext & c, const BenchOptions & options, const CameraFrame & frame, double threshold,
           double change)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const bool limited = renderer->GetMode() == DependentRenderingEnums::Mode::Fused ||
                       renderer->GetMode() == DependentRenderingEnums::Mode::Dependent;
  const bool withDependent = renderer->GetMode() != DependentRenderingEnums::Mode::Reference;
  auto at = [&](double step) {
    GroundTruthRenderer::Settings s;
    s.Step = step;
    s.Threshold = threshold;
    s.Shading = renderer->GetShading();
    s.DepthLimit = limited;
    s.EarlyTermination = true;
    s.Phong = renderer->GetPhong();
    GroundTruthRenderer truth(c.Reference, withDependent ? c.Dependent.GetPointer() : nullptr,
                              c.ReferenceFunction, withDependent ? c.DependentFunction.GetPointer() : nullptr,
                              frame, s, c.Transform);
    Truth t;
    t.Step = step;
    const auto start = Clock::now();
    t.Pixels = truth.RenderAll();
    RGBAImageType::Pointer ref, dep;
    ToImages(t.Pixels, renderer->GetReferenceOutput(), ref, dep);
    t.Picture = c.Picture(ref, dep);
    std::cerr << "depvr bench: model ground truth (threshold " << threshold << ", early termination) at step "
              << step << " mm in " << static_cast<int>(Since(start)) << " ms" << std::endl;
    return t;
  };
  Truth previous = at(1.0 / 16.0);
  Truth current = at(1.0 / 32.0);
  for (;;)
  {
    current.Change = PictureGreyError(previous.Picture, current.Picture).Rmse;
    if (current.Change < change || current.Step <= options.TruthMinimumStep + 1e-12)
      break;
    previous = std::move(current);
    current = at(previous.Step / 2.0);
  }
  return current;
}

/** Renders with the settings of `row` (its median time of --accuracy-repeats) and scores it. */
void
MeasureToleranceRow(BenchContext & c, const BenchOptions & options, const Truth & truth, ToleranceRow & row)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  renderer->SetStep(row.Settings.Step);
  renderer->SetReferenceOpacityFloor(row.Settings.ReferenceFloor);
  renderer->SetDependentOpacityFloor(row.Settings.DependentFloor);
  std::vector<double> times;
  for (unsigned int r = 0; r < std::max(1u, options.AccuracyRepeats); ++r)
  {
    renderer->Modified();
    const auto t = Clock::now();
    renderer->Update();
    times.push_back(Since(t));
  }
  row.Milliseconds = Median(times);
  row.Samples = renderer->GetReferenceSampleCount() + renderer->GetDependentSampleCount();
  row.Error = PictureGreyError(c.Picture(renderer->GetReferenceOutput(), renderer->GetDependentOutput()),
                               truth.Picture);
}

/** The tolerance table: fixed steps and --tolerance E for E in {0.25, 0.5, 1, 2, 4}, against the
 * model's ground truth, with whether each E meets RMSE <= E and p99 <= 2 E. */
Json
RunToleranceTable(BenchContext & c, const BenchOptions & options, const CameraFrame & frame,
                  const DependentRenderingImageFilter::SizeType & size)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const double threshold = renderer->GetThreshold();
  const std::vector<double> steps{ 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125 };
  const std::vector<double> tolerances{ 0.25, 0.5, 1.0, 2.0, 4.0 };
  // Converged to a tenth of the smallest budget.
  const Truth truth = ModelTruth(c, options, frame, threshold, 0.1 * tolerances.front());
  const double longest = LongestRayMm(c.Reference);
  const double originalReferenceFloor = renderer->GetReferenceOpacityFloor();
  const double originalDependentFloor = renderer->GetDependentOpacityFloor();
  std::vector<ToleranceRow> rows;
  renderer->SetEmptySpaceSkipping(true);
  for (double step : steps)
  {
    ToleranceRow row;
    row.Settings.Step = step;
    row.Settings.ReferenceFloor = row.Settings.DependentFloor = ClassificationTable::kOpacityFloorPerMm;
    MeasureToleranceRow(c, options, truth, row);
    rows.push_back(row);
  }
  for (double e : tolerances)
  {
    ToleranceRow row;
    row.Tolerance = e;
    const auto start = Clock::now();
    row.Settings = ChooseToleranceSettings(e, renderer, c.Picture, longest);
    row.ChoiceMilliseconds = Since(start);
    MeasureToleranceRow(c, options, truth, row);
    rows.push_back(row);
  }
  renderer->SetReferenceOpacityFloor(originalReferenceFloor);
  renderer->SetDependentOpacityFloor(originalDependentFloor);
  std::cout << std::defaultfloat << std::setprecision(6) << "\ntolerance (" << size[0] << "x" << size[1]
            << ", threshold " << threshold << ", grey levels against the model's ground truth at step "
            << truth.Step << " mm, change on halving " << truth.Change << ")\n"
            << "tolerance  step_mm   ref_floor  dep_floor   ms/frame    samples   rmse     p99      max      bound\n";
  Json j = Json::array();
  for (const ToleranceRow & r : rows)
  {
    const bool fixed = r.Tolerance == 0.0;
    const bool met = fixed || (r.Error.Rmse <= r.Tolerance && r.Error.P99 <= 2.0 * r.Tolerance);
    std::cout << std::left << std::setw(9) << (fixed ? std::string("fixed") : std::to_string(r.Tolerance).substr(0, 4))
              << std::right << std::fixed << std::setprecision(4) << std::setw(9) << r.Settings.Step
              << std::scientific << std::setprecision(2) << std::setw(11) << r.Settings.ReferenceFloor
              << std::setw(11) << r.Settings.DependentFloor << std::fixed << std::setw(11) << r.Milliseconds
              << std::setw(11) << r.Samples << std::setprecision(3) << std::setw(9) << r.Error.Rmse << std::setw(9)
              << r.Error.P99 << std::setw(9) << r.Error.Max << "   " << (fixed ? "" : (met ? "met" : "MISSED"))
              << (fixed ? "" : " (step found in " + std::to_string(static_cast<int>(r.ChoiceMilliseconds)) + " ms)")
              << std::defaultfloat << '\n';
    j.push_back({ { "tolerance", fixed ? Json(nullptr) : Json(r.Tolerance) },
                  { "step_mm", r.Settings.Step },
                  { "reference_opacity_floor_per_mm", r.Settings.ReferenceFloor },
                  { "dependent_opacity_floor_per_mm", r.Settings.DependentFloor },
                  { "ms_per_frame", r.Milliseconds },
                  { "samples", r.Samples },
                  { "rmse_grey", r.Error.Rmse },
                  { "p99_grey", r.Error.P99 },
                  { "max_grey", r.Error.Max },
                  { "bound_met", fixed ? Json(nullptr) : Json(met) },
                  { "choice_ms", r.ChoiceMilliseconds } });
  }
  return { { "threshold", threshold }, { "truth_step_mm", truth.Step }, { "truth_change_grey", truth.Change },
           { "rows", j } };
}

/** The time-vs-error table: steps x thresholds x skipping against a converged ground truth. */
Json
RunAccuracy(BenchContext & c, const BenchOptions & options)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const auto originalSize = renderer->GetSize();
  const double originalStep = renderer->GetStep();
  const double originalThreshold = renderer->GetThreshold();
  const bool originalSkipping = renderer->GetEmptySpaceSkipping();
  const DependentRenderingImageFilter::SizeType size = ParseAccuracySize(options.AccuracySize);
  renderer->SetSize(size);
  renderer->SetReferenceColorRequired(true);
  renderer->UpdateOutputInformation();
  const CameraFrame frame = renderer->GetCameraFrame();

  const Json tolerance = RunToleranceTable(c, options, frame, size);
  if (options.ToleranceOnly)
  {
    renderer->SetSize(originalSize);
    renderer->SetStep(originalStep);
    renderer->SetThreshold(originalThreshold);
    renderer->SetEmptySpaceSkipping(originalSkipping);
    return { { "size", { size[0], size[1] } }, { "tolerance", tolerance } };
  }
  const std::vector<double> steps{ 2.0, 1.0, 0.5, 0.25, 0.125 };
  const std::vector<double> thresholds{ 0.97, 0.99, 0.999 };
  Measurements m = MeasureRows(c, options, steps, thresholds);
  std::vector<Truth> truths = RefineTruths(c, options, frame, thresholds, m);
#ifdef DEPVR_WITH_VTK
  if (options.Vtk)
    AddVTKRows(c, options, frame, steps, truths.front(), m.Rows);
#else
  if (options.Vtk)
    throw UserError("--vtk", "this depvr was built without VTK (install libvtk9-dev and rebuild)");
#endif
  const Truth & current = SummarizeTruths(truths);

  PrintTable(m.Rows, current, size);
  if (!options.AccuracyCsv.empty())
    WriteCsv(m.Rows, current, options.AccuracyCsv);
  if (!options.AccuracyPlot.empty())
    WritePlot(m.Rows, options.AccuracyPlot);
  Json j = TableJson(m.Rows, current, size);
  j["tolerance"] = tolerance;

  renderer->SetSize(originalSize);
  renderer->SetStep(originalStep);
  renderer->SetThreshold(originalThreshold);
  renderer->SetEmptySpaceSkipping(originalSkipping);
  return j;
}

void
WritePlot(const std::vector<Row> & rows, const std::string & path)
{
  PlotSeries on{ "depvr fused, skipping on", { { 30, 80, 200 } }, {}, false, false };
  PlotSeries off{ "depvr fused, skipping off", { { 30, 80, 200 } }, {}, false, true };
  PlotSeries refpic{ "depvr reference picture", { { 40, 160, 60 } }, {}, false, true };
  PlotSeries vtk{ "vtk reference picture", { { 210, 40, 40 } }, {}, false, false };
  std::vector<std::array<double, 2>> fused;
  for (const Row & r : rows)
  {
    if (r.Renderer == "vtk")
    {
      vtk.Points.push_back({ { r.Milliseconds, r.ReferencePicture.Rmse } });
      continue;
    }
    (r.Skipping ? on : off).Points.push_back({ { r.Milliseconds, r.Fused.Rmse } });
    fused.push_back({ { r.Milliseconds, r.Fused.Rmse } });
    if (r.Skipping && r.Threshold == rows.front().Threshold)
      refpic.Points.push_back({ { r.Milliseconds, r.ReferencePicture.Rmse } });
  }
  PlotSeries front{ "pareto front (fused)", { { 240, 150, 0 } }, {}, true, false };
  for (std::size_t i : ParetoFront(fused))
    front.Points.push_back(fused[i]);
  std::vector<PlotSeries> series{ front, on, off, refpic };
  if (!vtk.Points.empty())
    series.push_back(vtk);
  AtomicOutputs files;
  files.Write(LogLogPlot(series, "ms per frame", "rmse against ground truth"), path);
  files.Commit();
}

/** Wall, CPU and pass times of every turntable frame, the samples of all, and the first frame. */
struct TurntableTimes
{
  double FirstMs = 0.0;
  double FirstPrecomputeMs = 0.0; // with the grids' build
  std::vector<double> FrameMs, RefMs, DepMs, CpuMs, PreMs;
  uint64_t RefSamples = 0, DepSamples = 0;
};

/** Renders the first frame, then the turntable of --frames views; puts the camera back at its azimuth. */
TurntableTimes
RunTurntable(BenchContext & c, const BenchOptions & options)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  Camera * camera = c.RenderCamera;
  const double baseAzimuth = camera->GetAzimuth();
  TurntableTimes t;
  // The first frame builds the block grids; it is reported apart from the turntable.
  const auto startFirst = Clock::now();
  renderer->Update();
  t.FirstMs = Since(startFirst);
  t.FirstPrecomputeMs = renderer->GetPrecomputeMilliseconds();

  for (unsigned int k = 0; k < options.Frames; ++k)
  {
    camera->SetAzimuth(baseAzimuth + 360.0 * k / options.Frames);
    renderer->Modified(); // every frame renders, also one whose camera did not move
    const auto start = Clock::now();
    const std::clock_t cpu = std::clock();
    renderer->Update();
    c.Picture(renderer->GetReferenceOutput(), renderer->GetDependentOutput());
    t.FrameMs.push_back(Since(start));
    // Process CPU time of all threads: a measure of work that other load on the machine
    // disturbs less than wall time does.
    t.CpuMs.push_back(1000.0 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC);
    t.RefMs.push_back(renderer->GetReferencePassMilliseconds());
    t.PreMs.push_back(renderer->GetPrecomputeMilliseconds());
    t.DepMs.push_back(renderer->GetDependentPassMilliseconds());
    t.RefSamples += renderer->GetReferenceSampleCount();
    t.DepSamples += renderer->GetDependentSampleCount();
  }
  camera->SetAzimuth(baseAzimuth);
  return t;
}

/** The settings and the turntable's times, samples and inputs as the bench's JSON. */
Json
TurntableJson(const BenchContext & c, const BenchOptions & options, const TurntableTimes & t)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  double totalMs = 0.0;
  for (double ms : t.FrameMs)
    totalMs += ms;
  const double samplesPerFrame = static_cast<double>(t.RefSamples + t.DepSamples) / options.Frames;
  const double inputBytes =
    4.0 * static_cast<double>(
            c.Reference->GetLargestPossibleRegion().GetNumberOfPixels() +
            (c.Dependent ? c.Dependent->GetLargestPossibleRegion().GetNumberOfPixels() : 0));
  const auto size = renderer->GetSize();
  Json j;
  j["frames"] = options.Frames;
  j["threads"] = c.Threads;
  j["size"] = { size[0], size[1] };
  j["step_mm"] = renderer->GetStep();
  j["threshold"] = renderer->GetThreshold();
  j["mode"] = ToString(renderer->GetMode());
  j["depth_limit"] = ToString(renderer->GetDepthLimit());
  j["skipping"] = renderer->GetEmptySpaceSkipping();
  j["vectorize"] = renderer->GetVectorized();      // asked for
  j["vectorized"] = renderer->GetUsedVectorized(); // what ran
  j["shading"] = renderer->GetShading();
  j["median_ms"] = Median(t.FrameMs);
  j["min_ms"] = *std::min_element(t.FrameMs.begin(), t.FrameMs.end());
  j["max_ms"] = *std::max_element(t.FrameMs.begin(), t.FrameMs.end());
  j["cpu_median_ms"] = Median(t.CpuMs);
  j["reference_pass_median_ms"] = Median(t.RefMs);
  j["dependent_pass_median_ms"] = Median(t.DepMs);
  j["precompute_median_ms"] = Median(t.PreMs); // tables, block flags, footprints: before the rays
  j["first_frame_ms"] = t.FirstMs;
  j["first_frame_precompute_ms"] = t.FirstPrecomputeMs; // block grids built and classified, cell flags
  j["read_ms"] = c.ReadMilliseconds;
  j["samples"] = samplesPerFrame;
  j["reference_samples"] = static_cast<double>(t.RefSamples) / options.Frames;
  j["dependent_samples"] = static_cast<double>(t.DepSamples) / options.Frames;
  j["samples_per_second"] = totalMs > 0 ? samplesPerFrame * options.Frames / (totalMs / 1000.0) : 0.0;
  j["reference_empty_fraction"] = renderer->GetReferenceEmptyFraction();
  j["dependent_empty_fraction"] = renderer->GetDependentEmptyFraction();
  j["input_float_mb"] = inputBytes / (1024.0 * 1024.0);
  return j;
}

/** The turntable's summary on stdout, from its times and its JSON. */
void
PrintTurntable(const BenchContext & c, const BenchOptions & options, const TurntableTimes & t, const Json & j)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const auto size = renderer->GetSize();
  const double samplesPerFrame = j["samples"].get<double>();
  std::cout << "depvr bench: " << options.Frames << " frames " << size[0] << "x" << size[1] << ", step "
            << renderer->GetStep() << " mm, " << c.Threads << " threads, " << ToString(renderer->GetMode())
            << ", " << ToString(renderer->GetDepthLimit()) << ", skipping "
            << (renderer->GetEmptySpaceSkipping() ? "on" : "off")
            << (renderer->GetUsedVectorized() ? ", 4-sample batches (AVX2)" : "")
            << "\n  frame ms: median " << std::fixed << std::setprecision(2) << Median(t.FrameMs) << "  min "
            << j["min_ms"].get<double>() << "  max " << j["max_ms"].get<double>() << "  (reference pass "
            << Median(t.RefMs) << ", dependent pass " << Median(t.DepMs) << ", set-up " << Median(t.PreMs)
            << ")\n  first frame " << t.FirstMs << " ms (set-up " << t.FirstPrecomputeMs
            << "); CPU per frame (all threads) " << Median(t.CpuMs) << " ms; samples/frame "
            << std::setprecision(0) << samplesPerFrame << " (" << std::setprecision(1)
            << j["samples_per_second"].get<double>() / 1e6 << " M/s)" << std::endl;
}

#ifdef DEPVR_WITH_VTK
/** VTK's reference alone on the first view, timed as the turntable was; adds the ratios to the JSON. */
void
CompareWithVTK(BenchContext & c, const BenchOptions & options, const CameraFrame & first,
               const TurntableTimes & t, Json & j)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const auto * piecewise = &PiecewiseForVTK(c.ReferenceFunction);
  const VTKRenderResult v = RenderReferenceWithVTK(c.Reference, *piecewise, first, renderer->GetStep(),
                                                   renderer->GetShading(), renderer->GetPhong(), c.Threads,
                                                   options.Frames);
  const double vtkMedian = Median(v.Milliseconds);
  if (!options.VtkPicture.empty())
  {
    AtomicOutputs files;
    files.Write(ToPicture(v.Picture), options.VtkPicture);
    files.Commit();
  }
  j["vtk_reference_median_ms"] = vtkMedian;
  j["vtk_first_ms"] = v.FirstMilliseconds;
  j["pair_over_vtk"] = vtkMedian > 0 ? Median(t.FrameMs) / vtkMedian : 0.0;
  // CPU time is disturbed less by other load than wall time (VTK's X server work not counted).
  const double vtkCpu = Median(v.CpuMilliseconds);
  j["vtk_reference_cpu_median_ms"] = vtkCpu;
  j["pair_over_vtk_cpu"] = vtkCpu > 0 ? Median(t.CpuMs) / vtkCpu : 0.0;
  std::cout << "  VTK vtkFixedPointVolumeRayCastMapper, reference alone, same view/size/step: median "
            << std::fixed << std::setprecision(2) << vtkMedian << " ms (first " << v.FirstMilliseconds
            << " ms); depvr pair / VTK single = " << j["pair_over_vtk"].get<double>() << "; in CPU time "
            << Median(t.CpuMs) << " / " << vtkCpu << " = " << j["pair_over_vtk_cpu"].get<double>() << std::endl;
}
#endif
} // namespace

void
AddBenchOptions(CLI::App & app, BenchOptions & o)
{
  app.add_option("--frames", o.Frames, "turntable frames: frame k at azimuth + 360 k / N")->capture_default_str();
  app.add_option("--json", o.Json, "write the results as JSON");
  app.add_flag("--accuracy", o.Accuracy,
               "also measure the time-vs-error table (steps 2..0.125 mm x thresholds x skipping) against a "
               "double-precision ground truth");
  app.add_option("--accuracy-size", o.AccuracySize, "picture size WxH of the accuracy table")->capture_default_str();
  app.add_option("--accuracy-repeats", o.AccuracyRepeats, "timed renders per table row (median)")
    ->capture_default_str();
  app.add_option("--accuracy-csv", o.AccuracyCsv, "write the table as CSV");
  app.add_option("--truth-min-step", o.TruthMinimumStep, "finest ground-truth step, mm (refinement stops there)")
    ->capture_default_str();
  app.add_option("--vtk-picture", o.VtkPicture, "write VTK's picture of the first view (.png)");
  app.add_flag("--vtk", o.Vtk,
               "also time VTK's vtkFixedPointVolumeRayCastMapper on the reference alone, side by side (needs an X "
               "display: xvfb-run)");
  app.add_option("--accuracy-plot", o.AccuracyPlot, "write log time vs log RMSE as PNG, Pareto front marked");
  app.add_flag("--accuracy-tolerance-only", o.ToleranceOnly,
               "with --accuracy: only the tolerance rows (fixed steps and --tolerance 0.25..4 against the model's "
               "ground truth), not the steps x thresholds x skipping table");
}

void
CheckBenchOptions(const BenchOptions & o)
{
  if (o.Frames < 1 || o.Frames > 100000)
    throw UserError("--frames", "must be from 1 to 100000");
  unsigned int w = 0, h = 0;
  char x = 0;
  std::istringstream s(o.AccuracySize);
  if (!(s >> w >> x >> h) || (x != 'x' && x != 'X') || w < 1 || h < 1 || w > 4096 || h > 4096 || !s.eof())
    throw UserError("--accuracy-size", "'" + o.AccuracySize + "' is not of the form WxH (1..4096)");
  if (!(o.TruthMinimumStep > 0.0 && o.TruthMinimumStep <= 1.0 / 16.0))
    throw UserError("--truth-min-step", "must be in (0, 1/16] mm (the ground truth starts at 1/16 mm and halves)");
  if (o.AccuracyRepeats < 1)
    throw UserError("--accuracy-repeats", "must be at least 1");
  if (o.ToleranceOnly && !o.Accuracy)
    throw UserError("--accuracy-tolerance-only", "needs --accuracy");
  if (!o.VtkPicture.empty() && !o.Vtk)
    throw UserError("--vtk-picture", "needs --vtk");
  if (!o.Json.empty())
    CheckOutputPath(o.Json + ".png", "--json", true, false); // the directory is what matters
  if (!o.AccuracyCsv.empty())
    CheckOutputPath(o.AccuracyCsv + ".png", "--accuracy-csv", true, false);
  if (!o.AccuracyPlot.empty())
    CheckOutputPath(o.AccuracyPlot, "--accuracy-plot", true, false);
  if (!o.VtkPicture.empty())
    CheckOutputPath(o.VtkPicture, "--vtk-picture", true, false);
}

int
RunBench(const std::vector<std::string> & args)
{
  BenchOptions options;
  return RunRenderOrBench(args, &options);
}

int
RunBenchLoop(BenchContext & c, const BenchOptions & options)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  Camera * camera = c.RenderCamera;
  camera->ClearFixedFraming();
  renderer->UpdateOutputInformation();
  const CameraFrame first = renderer->GetCameraFrame();
  camera->SetFixedFraming(first.Center, first.PixelSpacing * camera->GetZoom());

#ifdef DEPVR_WITH_VTK
  if (options.Vtk)
  {
    // Before the turntable: a missing display or an unusable transfer function is bad input,
    // and its message should not wait for a minute of rendering.
    PiecewiseForVTK(c.ReferenceFunction);
    CheckVTKComparison(c.Reference);
  }
#endif
  const TurntableTimes times = RunTurntable(c, options);
  Json j = TurntableJson(c, options, times);
  PrintTurntable(c, options, times, j);
#ifdef DEPVR_WITH_VTK
  if (options.Vtk)
    CompareWithVTK(c, options, first, times, j);
#else
  if (options.Vtk)
    throw UserError("--vtk", "this depvr was built without VTK (install libvtk9-dev and rebuild)");
#endif
  if (options.Accuracy)
  {
    j["accuracy"] = RunAccuracy(c, options);
  }
  j["peak_rss_mb"] = PeakRssMegabytes();
  j["peak_rss_over_inputs"] = j["peak_rss_mb"].get<double>() / std::max(1e-9, j["input_float_mb"].get<double>());
  std::cout << "  peak RSS " << std::fixed << std::setprecision(1) << j["peak_rss_mb"].get<double>() << " MB ("
            << std::setprecision(2) << j["peak_rss_over_inputs"].get<double>() << " x the float voxels of the inputs)"
            << std::endl;
  if (!options.Json.empty())
  {
    AtomicOutputs files;
    files.WriteText(j.dump(2) + "\n", options.Json);
    files.Commit();
  }
  return kExitSuccess;
}

} // namespace depvr
