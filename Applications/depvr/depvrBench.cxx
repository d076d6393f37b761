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
#include <cstdlib>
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
using namespace bench;

double
PeakRssMegabytes()
{
  struct rusage usage;
  ::getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0; // kB on Linux
}


/** The resident memory now (VmRSS), MB; 0 where /proc/self/status cannot be read. */
double
CurrentRssMegabytes()
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.compare(0, 6, "VmRSS:") == 0)
    {
      return std::atof(line.c_str() + 6) / 1024.0; // kB
    }
  }
  return 0.0;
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
  // Before anything is read: the shared libraries' pages and the CLI, which the peak RSS
  // counts too but which do not grow with the inputs.
  options.StartRssMb = CurrentRssMegabytes();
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
  // What the run added to the process as it started (the libraries' resident pages, about 45 MB
  // with DEPVR_SHARED_LIBS): the memory that grows with the inputs.
  const double added = std::max(0.0, j["peak_rss_mb"].get<double>() - options.StartRssMb);
  j["peak_rss_baseline_mb"] = options.StartRssMb;
  j["peak_rss_added_mb"] = added;
  j["peak_rss_added_over_inputs"] = added / std::max(1e-9, j["input_float_mb"].get<double>());
  std::cout << "  peak RSS " << std::fixed << std::setprecision(1) << j["peak_rss_mb"].get<double>() << " MB ("
            << std::setprecision(2) << j["peak_rss_over_inputs"].get<double>() << " x the float voxels of the inputs); "
            << std::setprecision(1) << added << " MB above the " << options.StartRssMb << " MB resident at start ("
            << std::setprecision(2) << j["peak_rss_added_over_inputs"].get<double>() << " x)" << std::endl;
  if (!options.Json.empty())
  {
    AtomicOutputs files;
    files.WriteText(j.dump(2) + "\n", options.Json);
    files.Commit();
  }
  return kExitSuccess;
}

} // namespace depvr
