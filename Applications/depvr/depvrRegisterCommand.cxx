// depvr register: rigid Mattes-MI registration of a moving volume (PET) to a fixed one (MRI).
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrITKErrorText.h"
#include "depvrResampleVolume.h"
#include "depvrRigidRegistration.h"
#include "depvrTargetRegistrationError.h"
#include "depvrVolumeIO.h"
#include "depvrVolumeStatistics.h"
#include "itkAffineTransform.h"
#include "itkMultiThreaderBase.h"
#include "nlohmann/json.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

namespace depvr
{
namespace
{
constexpr std::size_t kMinimumRegistrationVoxels = 4; // per axis: ITK's B-spline sampling
constexpr double kUnevaluatedMetric = 1e300;          // ITK reports an unevaluated metric as DBL_MAX
} // namespace

namespace
{
std::string
SidecarOf(const std::string & path)
{
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + ".json";
  return path.substr(0, dot) + ".json";
}

template <typename T>
std::vector<T>
ParseLevels(const std::string & text, const char * option)
{
  std::vector<T> out;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
  {
    char * end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0)
      throw UserError(option, "'" + text + "' is not a comma-separated list of non-negative numbers");
    if (std::is_integral<T>::value && (v < 1.0 || std::floor(v) != v || v > 64.0))
      throw UserError(option, "'" + text + "': shrink factors are whole numbers from 1 to 64");
    out.push_back(static_cast<T>(v));
  }
  if (out.empty() || text.back() == ',')
    throw UserError(option, "'" + text + "' is not a comma-separated list of numbers");
  return out;
}

nlohmann::json
MatrixJson(const itk::Matrix<double, 3, 3> & m)
{
  nlohmann::json rows = nlohmann::json::array();
  for (unsigned int r = 0; r < 3; ++r)
    rows.push_back({ m(r, 0), m(r, 1), m(r, 2) });
  return rows;
}
} // namespace

int
RunRegister(const std::vector<std::string> & args)
{
  std::string fixedPath, movingPath, output, resampled, interpolation = "linear", truePath, json;
  std::string fixedMaskPath, movingMaskPath;
  bool noRotationSearch = false;
  std::string memory = "8G", shrinkText = "4,2,1", sigmaText = "2,1,0";
  ReadOptions fixedRead, movingRead;
  unsigned int bins = RigidRegistration::kHistogramBinsDefault;
  unsigned int samples = RigidRegistration::kSamplesPerLevelDefault;
  unsigned int iterations = RigidRegistration::kIterationsDefault;
  unsigned int threads = 0;
  int seed = RigidRegistration::kRandomSeedDefault;
  double learningRate = RigidRegistration::kLearningRateDefault;
  double fixedFWHM = RigidRegistration::kFixedFWHMDefault;
  double outlierFraction = RigidRegistration::kOutlierFractionDefault;
  double outlierSigma = RigidRegistration::kOutlierSigmaDefault;
  unsigned int outlierBins = RigidRegistration::kOutlierBinsDefault;

  CLI::App app("Rigid registration of a moving volume (PET) to a fixed volume (MRI) by Mattes mutual information.\n"
               "Writes the fixed point -> moving point transform, i.e. what 'depvr render --transform' reads with\n"
               "the fixed volume as reference and the moving one as dependent.",
               "depvr register");
  app.add_option("--fixed,-f", fixedPath, "fixed volume (the reference, e.g. the MRI), file or DICOM directory")
    ->required();
  app.add_option("--moving,-m", movingPath, "moving volume (the dependent, e.g. the PET), file or DICOM directory")
    ->required();
  app.add_option("--output,-o", output, "ITK transform file to write (.tfm or .txt); a .json report goes beside it")
    ->required();
  app.add_option("--resampled", resampled, "also write the moving volume resampled on the fixed grid (.nii.gz, ...)");
  app.add_option("--interpolation", interpolation, "linear | bspline | nearest, for --resampled")->capture_default_str();
  app.add_option("--true-transform", truePath,
                 "known fixed -> moving transform: report the target registration error over the fixed volume's "
                 "non-zero voxels");
  AddFrameOption(app, "--fixed-frame", fixedRead.Frame, "frame of a 4D fixed image");
  AddFrameOption(app, "--moving-frame", movingRead.Frame, "frame of a 4D moving image");
  app.add_option("--fixed-series", fixedRead.Series, "DICOM series of the fixed directory");
  app.add_option("--moving-series", movingRead.Series, "DICOM series of the moving directory");
  app.add_option("--memory-limit", memory, "largest volume read, as float (e.g. 8G, 512M)")->capture_default_str();
  app.add_option("--bins", bins, "histogram bins of the mutual information")->capture_default_str();
  app.add_option("--samples", samples, "fixed-image samples per level (random, fixed seed)")->capture_default_str();
  app.add_option("--seed", seed, "seed of the metric's random sampling")->capture_default_str();
  app.add_option("--iterations", iterations, "maximum optimiser iterations per level")->capture_default_str();
  app.add_option("--shrink", shrinkText, "shrink factors per level, coarse to fine")->capture_default_str();
  app.add_option("--sigmas", sigmaText, "Gaussian smoothing sigma per level, mm")->capture_default_str();
  app.add_option("--learning-rate", learningRate, "initial step at the coarsest level (about mm), halved per level")
    ->capture_default_str();
  app.add_option("--fixed-fwhm", fixedFWHM,
                 "blur the fixed volume by a Gaussian of this FWHM (mm) before the metric compares it, to a PET's "
                 "resolution (0: none)")
    ->capture_default_str();
  app.add_option("--outlier-fraction", outlierFraction,
                 "then run the finest level again without this fraction of the fixed mask: the regions whose "
                 "intensity pairs are least likely in the joint histogram (smoothed pointwise mutual information; 0: off)")
    ->capture_default_str();
  app.add_option("--outlier-sigma", outlierSigma,
                 "Gaussian sigma (mm) of the smoothing of the pointwise mutual information for --outlier-fraction")
    ->capture_default_str();
  app.add_option("--outlier-bins", outlierBins, "histogram bins of the finest level's run without the outliers")
    ->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0: all cores; 1: the same bits on every run)")
    ->capture_default_str();
  app.add_option("--fixed-mask", fixedMaskPath,
                 "where the metric samples: voxels above 0 of this volume (any grid; default: the fixed volume's "
                 "foreground above its background estimate, dilated by 4 to 8 mm)");
  app.add_option("--moving-mask", movingMaskPath,
                 "samples mapped outside its voxels above 0 are dropped (default: none; the moving foreground "
                 "only initialises)");
  app.add_flag("--no-rotation-search", noRotationSearch,
               "start from the foreground moments only, without the coarse search over 26 rotations");
  if (!ParseArguments(app, args))
  {
    return kExitSuccess;
  }
  const auto start = std::chrono::steady_clock::now();

  const uint64_t limit = ParseMemorySize(memory, "--memory-limit");
  fixedRead.MemoryLimitBytes = movingRead.MemoryLimitBytes = limit;
  InterpolationEnums::Interpolator interpolator;
  try
  {
    interpolator = InterpolatorFromString(interpolation);
  }
  catch (const std::invalid_argument & e)
  {
    throw UserError("--interpolation", e.what());
  }
  const auto shrink = ParseLevels<unsigned int>(shrinkText, "--shrink");
  const auto sigmas = ParseLevels<double>(sigmaText, "--sigmas");
  if (shrink.size() != sigmas.size())
    throw UserError("--sigmas", "needs one sigma per shrink factor (" + std::to_string(shrink.size()) + ")");
  if (bins < 5 || bins > 512)
    throw UserError("--bins", "must be from 5 to 512");
  if (!(fixedFWHM >= 0.0) || !std::isfinite(fixedFWHM) || fixedFWHM > 50.0)
    throw UserError("--fixed-fwhm", "must be from 0 to 50 (mm)");
  if (!(outlierFraction >= 0.0) || !(outlierFraction <= 0.5))
    throw UserError("--outlier-fraction", "must be from 0 to 0.5");
  if (!(outlierSigma > 0.0) || !(outlierSigma <= 50.0))
    throw UserError("--outlier-sigma", "must be above 0 and at most 50 (mm)");
  if (outlierBins < 5 || outlierBins > 512)
    throw UserError("--outlier-bins", "must be from 5 to 512");
  if (samples < 1000)
    throw UserError("--samples", "must be at least 1000");
  if (iterations < 1)
    throw UserError("--iterations", "must be at least 1");
  if (!(learningRate > 0.0) || !std::isfinite(learningRate))
    throw UserError("--learning-rate", "must be a positive number");
  CheckTransformOutputPath(output, "--output");
  const std::string sidecar = SidecarOf(output);
  if (!resampled.empty())
    CheckOutputPath(resampled, "--resampled", false, true);
  {
    std::vector<NamedOutput> files{ { "--output", output }, { "--output sidecar", sidecar } };
    if (!resampled.empty())
      files.push_back({ "--resampled", resampled });
    CheckDistinctOutputs(files, { fixedPath, movingPath, truePath, fixedMaskPath, movingMaskPath });
  }

  CheckThreadCount(threads);
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(
    threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency()));

  const VolumeType::Pointer fixed = ReadVolume(fixedPath, fixedRead);
  const VolumeType::Pointer moving = ReadVolume(movingPath, movingRead);
  for (const auto & in : { std::make_pair(&fixedPath, fixed.GetPointer()), std::make_pair(&movingPath, moving.GetPointer()) })
  {
    double lo, hi;
    FiniteRange(in.second, lo, hi); // NaN when no voxel is finite
    if (std::isnan(lo))
      throw UserError(*in.first, "has no finite voxel to register");
    if (!(hi > lo))
    {
      // Mutual information of a constant image is undefined; ITK failed with "A spacing of 0
      // is not allowed" from its joint histogram.
      std::ostringstream msg;
      msg << "is constant (every finite voxel is " << lo << "): registration needs contrast";
      throw UserError(*in.first, msg.str());
    }
    // ITK needs 4 voxels per axis for its B-spline sampling, and 2 per axis at the coarsest level
    // (a 6-voxel axis shrunk 4 times is one voxel: "A spacing of 0 is not allowed"); its own
    // messages came out as a question about overlap.
    const unsigned coarsest = *std::max_element(shrink.begin(), shrink.end());
    const std::size_t needed = std::max<std::size_t>(kMinimumRegistrationVoxels, 2 * coarsest);
    const auto size = in.second->GetLargestPossibleRegion().GetSize();
    for (unsigned a = 0; a < 3; ++a)
      if (size[a] < needed)
        throw UserError(*in.first, "has " + std::to_string(size[a]) + " voxel(s) along axis " + std::to_string(a) +
                                     "; registration with --shrink up to " + std::to_string(coarsest) +
                                     " needs at least " + std::to_string(needed) + " along each axis");
  }
  VolumeType::Pointer fixedMask, movingMask;
  for (const auto & m : { std::make_pair(&fixedMaskPath, &fixedMask), std::make_pair(&movingMaskPath, &movingMask) })
  {
    if (m.first->empty())
      continue;
    ReadOptions read;
    read.MemoryLimitBytes = limit;
    *m.second = ReadVolume(*m.first, read);
    double lo, hi;
    FiniteRange(*m.second, lo, hi);
    if (!(hi > 0.0))
      throw UserError(*m.first, "has no voxel above 0: a mask is the voxels above 0");
  }
  AffineTransformType::ConstPointer truth;
  if (!truePath.empty())
    truth = ReadAffineTransform(truePath);

  auto registration = RigidRegistration::New();
  registration->SetFixedImage(fixed);
  registration->SetMovingImage(moving);
  registration->SetNumberOfHistogramBins(bins);
  registration->SetSamplesPerLevel(samples);
  registration->SetRandomSeed(seed);
  registration->SetNumberOfIterations(iterations);
  registration->SetShrinkFactors(shrink);
  registration->SetSmoothingSigmasMm(sigmas);
  registration->SetLearningRate(learningRate);
  registration->SetFixedFWHMMm(fixedFWHM);
  registration->SetOutlierFraction(outlierFraction);
  registration->SetOutlierSigmaMm(outlierSigma);
  registration->SetOutlierBins(outlierBins);
  registration->SetFixedMaskImage(fixedMask);
  registration->SetMovingMaskImage(movingMask);
  registration->SetRotationSearch(!noRotationSearch);
  registration->SetLogger([](const std::string & line) { std::cerr << line << std::endl; });
  try
  {
    registration->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    // The metric fails when the images do not overlap at all (no valid samples).
    throw UserError("register", "registration failed, do the volumes overlap? (" + ITKErrorText(e) + ")");
  }
  // ITK reports a metric it could not evaluate (no valid sample pairs, a volume without
  // contrast) as the largest double and stops after one iteration: that is no registration.
  if (!(std::abs(registration->GetFinalMetricValue()) < kUnevaluatedMetric))
  {
    std::ostringstream msg;
    msg << "registration failed: the metric could not be evaluated (final value "
        << registration->GetFinalMetricValue() << "; do the volumes overlap, and do both have contrast?)";
    throw UserError("register", msg.str());
  }
  const auto * rigid = registration->GetTransform();
  // Written as an affine transform (same matrix, centre and translation): the linear type that
  // ITK, 3D Slicer, ANTs and ITK-SNAP all read.
  auto affine = itk::AffineTransform<double, 3>::New();
  affine->SetCenter(rigid->GetCenter());
  affine->SetMatrix(rigid->GetMatrix());
  affine->SetTranslation(rigid->GetTranslation());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  nlohmann::json j;
  j["command"] = "register";
  j["depvr_version"] = DEPVR_VERSION;
  j["fixed"] = fixedPath;
  j["moving"] = movingPath;
  j["transform"] = output;
  j["convention"] = "fixed (reference) point -> moving (dependent) point, LPS mm";
  j["type"] = "rigid (VersorRigid3DTransform), written as AffineTransform_double_3_3";
  j["center_mm"] = { rigid->GetCenter()[0], rigid->GetCenter()[1], rigid->GetCenter()[2] };
  j["matrix"] = MatrixJson(rigid->GetMatrix());
  j["translation_mm"] = { rigid->GetTranslation()[0], rigid->GetTranslation()[1], rigid->GetTranslation()[2] };
  j["versor_parameters"] = std::vector<double>(rigid->GetParameters().begin(), rigid->GetParameters().end());
  j["initialization"] = registration->GetInitialization();
  j["non_finite_voxels"] = { { "fixed", registration->GetFixedNonFiniteVoxels() },
                             { "moving", registration->GetMovingNonFiniteVoxels() },
                             { "read_as", "the image's smallest finite value" } };
  {
    auto maskJson = [](const ForegroundMask & m, const std::string & path) {
      return nlohmann::json{ { "source", path.empty() ? "automatic (foreground above the background threshold, dilated)"
                                                      : path },
                             { "threshold", m.Threshold },
                             { "foreground_voxels", m.ForegroundVoxels },
                             { "inside_fraction", m.InsideFraction },
                             { "centre_of_mass_mm", { m.CentreOfMass[0], m.CentreOfMass[1], m.CentreOfMass[2] } } };
    };
    j["fixed_mask"] = maskJson(registration->GetFixedMask(), fixedMaskPath);
    j["moving_mask"] = maskJson(registration->GetMovingMask(), movingMaskPath);
    j["moving_mask"]["used_by_metric"] = !movingMaskPath.empty();
  }
  j["rotation_search"] = { { "enabled", !noRotationSearch },
                           { "start_metric", registration->GetInitialMetricValue() },
                           { "best_metric", registration->GetRotationSearchBestValue() },
                           { "taken", registration->GetRotationSearchUsed() },
                           { "rotation_deg", registration->GetRotationSearchDegrees() } };
  j["threads"] = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  j["metric"] = "Mattes mutual information (negated: lower is better)";
  j["final_metric"] = registration->GetFinalMetricValue();
  nlohmann::json levels = nlohmann::json::array();
  for (const auto & l : registration->GetLevelReports())
    levels.push_back({ { "shrink", l.ShrinkFactor }, { "sigma_mm", l.SmoothingSigmaMm }, { "iterations", l.Iterations },
                       { "metric", l.Metric }, { "stop", l.StopCondition }, { "seconds", l.Seconds } });
  j["levels"] = levels;
  j["outlier_rejection"] = { { "voxels", registration->GetOutlierVoxels() },
                             { "excluded", registration->GetOutlierExcluded() },
                             { "final_level_rerun", registration->GetOutlierExcluded() > 0 } };
  j["parameters"] = { { "bins", bins }, { "samples_per_level", samples }, { "seed", seed }, { "iterations", iterations },
                      { "shrink", shrink }, { "sigmas_mm", sigmas }, { "learning_rate", learningRate }, { "fixed_fwhm_mm", fixedFWHM },
                      { "outlier_fraction", outlierFraction }, { "outlier_sigma_mm", outlierSigma },
                      { "outlier_bins", outlierBins },
                      { "minimum_step", registration->GetMinimumStepLength() } };
  j["iterations_total"] = [&] {
    unsigned int n = 0;
    for (const auto & l : registration->GetLevelReports())
      n += l.Iterations;
    return n;
  }();
  j["seconds"] = seconds;
  std::ostringstream summary;
  summary << std::setprecision(6) << "register: final metric " << registration->GetFinalMetricValue() << " in "
          << std::fixed << std::setprecision(1) << seconds << " s";
  if (truth)
  {
    const auto tre = ComputeTargetRegistrationError(rigid, truth, fixed, 2);
    j["target_registration_error_mm"] = { { "mean", tre.Mean }, { "max", tre.Maximum }, { "points", tre.Points },
                                          { "true_transform", truePath } };
    summary << std::setprecision(3) << "; TRE over " << tre.Points << " fixed voxels: mean " << tre.Mean
            << " mm, max " << tre.Maximum << " mm";
  }
  std::cerr << summary.str() << std::endl;

  AtomicOutputs files;
  files.WriteTransform(affine, output);
  files.WriteText(j.dump(2) + "\n", sidecar);
  if (!resampled.empty())
    files.Write(ResampleVolume(moving, fixed, affine, interpolator), resampled);
  files.Commit();
  return kExitSuccess;
}

} // namespace depvr
