#include "depvrBench.h"
#include "depvrBenchHelpers.h"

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
namespace bench
{
namespace
{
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

/** The ground truth of the table's view at one step and threshold, with its fused picture;
 * earlyTermination: the model's truth (rays stop at the threshold, as DESIGN.md's do). */
Truth
ComputeTruth(BenchContext & c, const CameraFrame & frame, double step, double threshold, bool earlyTermination = false)
{
  DependentRenderingImageFilter * renderer = c.Renderer;
  const bool limited = renderer->GetMode() == DependentRenderingEnums::Mode::Fused ||
                       renderer->GetMode() == DependentRenderingEnums::Mode::Dependent;
  GroundTruthRenderer::Settings s;
  s.Step = step;
  s.Threshold = threshold;
  s.Shading = renderer->GetShading();
  s.DepthLimit = limited;
  s.EarlyTermination = earlyTermination;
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
  std::cerr << "depvr bench: " << (earlyTermination ? "model " : "") << "ground truth (threshold " << threshold
            << (earlyTermination ? ", early termination" : "") << ") at step " << step << " mm in "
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
  auto at = [&](double step) { return ComputeTruth(c, frame, step, threshold, true); };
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
  const std::vector<double> steps{ 2.0, 1.0, 0.5, 0.25, 0.125, 0.0625, 0.03125, 0.015625 };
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
    // How the step was found: the estimates beside the fixed steps' measured errors above.
    std::ostringstream search;
    search << "depvr bench: --tolerance " << e << ": floors " << row.Settings.ReferenceFloor << ", "
           << row.Settings.DependentFloor << " (measured " << row.Settings.FloorRmse << " rmse, "
           << row.Settings.FloorP99 << " p99); steps tried (estimated rmse, p99):";
    for (std::size_t i = 0; i < row.Settings.StepsTried.size(); ++i)
      search << ' ' << row.Settings.StepsTried[i] << " (" << row.Settings.EstimatedRmse[i] << ", "
             << row.Settings.EstimatedP99[i] << ")";
    std::cerr << search.str() << std::endl;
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
                  { "choice_ms", r.ChoiceMilliseconds },
                  { "floor_error_rmse_grey", r.Settings.FloorRmse },
                  { "floor_error_p99_grey", r.Settings.FloorP99 },
                  { "steps_tried_mm", r.Settings.StepsTried },
                  { "estimated_rmse_grey", r.Settings.EstimatedRmse },
                  { "estimated_p99_grey", r.Settings.EstimatedP99 } });
  }
  return { { "threshold", threshold }, { "truth_step_mm", truth.Step }, { "truth_change_grey", truth.Change },
           { "rows", j } };
}

} // namespace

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


namespace
{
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
} // namespace
} // namespace bench
} // namespace depvr
