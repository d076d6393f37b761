#include "depvrRigidRegistration.h"

#include "depvrOutlierMask.h"
#include "itkCommand.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegistrationMethodv4.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkMattesMutualInformationImageToImageMetricv4.h"
#include "itkPointSet.h"
#include "itkRegistrationParameterScalesFromPhysicalShift.h"
#include "itkRegularStepGradientDescentOptimizerv4.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <chrono>
#include <iomanip>
#include <random>
#include <sstream>
#include <tuple>

namespace depvr
{
namespace
{
using TransformType = RigidRegistration::TransformType;
using MetricType = itk::MattesMutualInformationImageToImageMetricv4<VolumeType, VolumeType, VolumeType, double>;
using OptimizerType = itk::RegularStepGradientDescentOptimizerv4<double>;
using RegistrationType = itk::ImageRegistrationMethodv4<VolumeType, VolumeType, TransformType, VolumeType>;
using Clock = std::chrono::steady_clock;

std::string
Vector3(const itk::Vector<double, 3> & v)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return s.str();
}

/** At the start of each level: closes the previous level's report and sets this level's step. */
class LevelObserver : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(LevelObserver);
  using Self = LevelObserver;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  void
  Execute(const itk::Object *, const itk::EventObject &) override
  {}
  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    if (!itk::MultiResolutionIterationEvent().CheckEvent(&event))
      return;
    auto * registration = static_cast<RegistrationType *>(caller);
    this->CloseLevel();
    const unsigned int level = registration->GetCurrentLevel();
    Optimizer->SetLearningRate(LearningRate / static_cast<double>(1u << level));
    RigidRegistration::LevelReport r;
    r.ShrinkFactor = Shrink[level];
    r.SmoothingSigmaMm = Sigmas[level];
    Reports->push_back(r);
    Start = Clock::now();
    std::ostringstream s;
    s << "register: level " << level + 1 << "/" << Shrink.size() << " (shrink " << Shrink[level] << ", sigma "
      << Sigmas[level] << " mm, " << std::fixed << std::setprecision(1) << 100.0 * Percentages[level]
      << "% of the fixed voxels sampled)";
    Logger(s.str());
  }

  void
  CloseLevel()
  {
    if (Reports->empty() || Reports->back().Iterations > 0 || Reports->back().Seconds > 0.0)
      return;
    auto & r = Reports->back();
    r.Iterations = static_cast<unsigned int>(Optimizer->GetCurrentIteration());
    r.Metric = Optimizer->GetValue();
    r.StopCondition = Optimizer->GetStopConditionDescription();
    r.Seconds = std::chrono::duration<double>(Clock::now() - Start).count();
    std::ostringstream s;
    s << "register:   " << r.Iterations << " iterations, metric " << std::setprecision(6) << r.Metric << ", "
      << std::fixed << std::setprecision(1) << r.Seconds << " s";
    Logger(s.str());
  }

  OptimizerType * Optimizer{ nullptr };
  double LearningRate{ 1.0 };
  std::vector<unsigned int> Shrink;
  std::vector<double> Sigmas;
  std::vector<double> Percentages;
  std::vector<RigidRegistration::LevelReport> * Reports{ nullptr };
  std::function<void(const std::string &)> Logger;
  Clock::time_point Start;

protected:
  LevelObserver() = default;
};
} // namespace

RigidRegistration::RigidRegistration() = default;

namespace
{
/** image itself when all its voxels are finite; else a copy in which NaN and +-Inf read as the
 * smallest finite value (0 when there is none). count: the voxels replaced. */
VolumeType::ConstPointer
FiniteImage(const VolumeType * image, std::size_t & count)
{
  const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  const float * in = image->GetBufferPointer();
  count = 0;
  float lowest = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (std::isfinite(in[i]))
      lowest = std::min(lowest, in[i]);
    else
      ++count;
  }
  if (count == 0)
  {
    return image;
  }
  const float fill = std::isfinite(lowest) ? lowest : 0.0f;
  auto copy = VolumeType::New();
  copy->CopyInformation(image);
  copy->SetRegions(image->GetBufferedRegion());
  copy->Allocate();
  float * out = copy->GetBufferPointer();
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = std::isfinite(in[i]) ? in[i] : fill;
  }
  return copy;
}
} // namespace

void
RigidRegistration::Update()
{
  if (!m_FixedImage || !m_MovingImage)
  {
    itkExceptionMacro("RigidRegistration needs a fixed and a moving image");
  }
  if (m_ShrinkFactors.empty() || m_ShrinkFactors.size() != m_SmoothingSigmasMm.size())
  {
    itkExceptionMacro("RigidRegistration needs as many smoothing sigmas as shrink factors");
  }
  // The command line refuses these with its own messages; a library caller gets them here, before
  // ITK fails deep inside (0 bins) or a shift by the level count overflows (more than 31 levels).
  if (m_ShrinkFactors.size() > 31 ||
      std::any_of(m_ShrinkFactors.begin(), m_ShrinkFactors.end(), [](unsigned int s) { return s == 0; }))
  {
    itkExceptionMacro("RigidRegistration needs 1 to 31 levels with shrink factors of at least 1");
  }
  if (!(m_OutlierFraction >= 0.0 && m_OutlierFraction <= 0.5) || !(m_OutlierSigmaMm > 0.0) ||
      m_OutlierBins < 5 || m_NumberOfHistogramBins < 5)
  {
    itkExceptionMacro("RigidRegistration needs an outlier fraction from 0 to 0.5, an outlier sigma above 0 and at "
                      "least 5 histogram bins (outlier bins too)");
  }
  m_LevelReports.clear();
  // VNL aborts the process on a non-finite moment, and the metric's histogram has no bin for NaN.
  const VolumeType::ConstPointer fixedSharp = FiniteImage(m_FixedImage, m_FixedNonFiniteVoxels);
  const VolumeType::ConstPointer movingImage = FiniteImage(m_MovingImage, m_MovingNonFiniteVoxels);
  for (const auto & c : { std::make_pair("fixed", m_FixedNonFiniteVoxels), std::make_pair("moving", m_MovingNonFiniteVoxels) })
  {
    if (c.second > 0)
    {
      this->Log("register: " + std::to_string(c.second) + " NaN or infinite voxels of the " + c.first +
                " image read as its smallest finite value");
    }
  }

  // Masks: the foreground of each image (automatic) or the user's. The fixed mask is where the
  // metric samples; a moving mask drops the samples that map outside it.
  const ForegroundMask fixedForeground = ComputeForegroundMask(fixedSharp);
  const ForegroundMask movingForeground = ComputeForegroundMask(movingImage);
  m_FixedMask = m_FixedMaskImage ? MaskFromVolume(m_FixedMaskImage, fixedSharp) : fixedForeground;
  m_MovingMask = m_MovingMaskImage ? MaskFromVolume(m_MovingMaskImage, movingImage) : movingForeground;
  for (const auto & c : { std::make_tuple("fixed", &m_FixedMask, m_FixedMaskImage.IsNotNull()),
                          std::make_tuple("moving", &m_MovingMask, m_MovingMaskImage.IsNotNull()) })
  {
    std::ostringstream s;
    s << "register: " << std::get<0>(c) << " mask " << (std::get<2>(c) ? "given" : "automatic") << ", "
      << std::get<1>(c)->ForegroundVoxels << " foreground voxels above " << std::setprecision(4)
      << std::get<1>(c)->Threshold << ", " << std::fixed << std::setprecision(1)
      << 100.0 * std::get<1>(c)->InsideFraction << "% of the volume inside";
    this->Log(s.str());
  }
  if (m_FixedMask.InsideFraction <= 0.0)
  {
    itkExceptionMacro("the fixed mask holds no voxel of the fixed image");
  }

  // Initialisation: the centres of mass of the two foregrounds (background noise, which covers
  // most of a PET's field of view, would pull the centres of mass of the whole images). Those of
  // the given masks only when both are given: a mask of one image alone (a region of the brain)
  // has a centre of mass that the other image's whole foreground does not share.
  const bool bothGiven = m_FixedMaskImage && m_MovingMaskImage;
  const auto & fixedCentre = bothGiven ? m_FixedMask.CentreOfMass : fixedForeground.CentreOfMass;
  const auto & movingCentre = bothGiven ? m_MovingMask.CentreOfMass : movingForeground.CentreOfMass;
  m_InitialTransform = TransformType::New();
  m_InitialTransform->SetCenter(fixedCentre);
  m_InitialTransform->SetTranslation(movingCentre - fixedCentre);
  m_Initialization = "foreground moments";
  this->Log("register: foreground moments initialisation, translation " +
            Vector3(m_InitialTransform->GetTranslation()) + " mm");
  // The metric compares the fixed image blurred to the moving one's resolution: between a sharp
  // MRI and a blurred PET, the mutual information's optimum lies 0.1 to 0.2 mm off the true
  // alignment wherever the PET's uptake departs from the MRI's tissue classes (a hypometabolic
  // lobe); at matched resolution that offset is about two thirds as large (docs/registration.md).
  VolumeType::ConstPointer fixedImage = fixedSharp;
  if (m_FixedFWHMMm > 0.0)
  {
    auto blur = itk::SmoothingRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
    blur->SetInput(fixedSharp);
    blur->SetSigma(m_FixedFWHMMm / (2.0 * std::sqrt(2.0 * std::log(2.0)))); // physical units
    blur->Update();
    VolumeType::Pointer blurred = blur->GetOutput();
    blurred->DisconnectPipeline();
    fixedImage = blurred;
    std::ostringstream s;
    s << "register: fixed image blurred to " << m_FixedFWHMMm << " mm FWHM for the metric";
    this->Log(s.str());
  }
  if (m_RotationSearch)
  {
    this->SearchRotations(fixedImage, movingImage);
  }
  auto transform = TransformType::New();
  transform->SetFixedParameters(m_InitialTransform->GetFixedParameters());
  transform->SetParameters(m_InitialTransform->GetParameters());
  this->Optimise(fixedImage, movingImage, transform, m_FixedMask, m_ShrinkFactors, m_SmoothingSigmasMm, m_LearningRate, m_NumberOfHistogramBins);

  // Outlier rejection: a region whose uptake does not follow the fixed image's tissue classes (a
  // hypometabolic lobe, a tumour) pulls mutual information's optimum towards aligning it. At the
  // converged transform such a region's intensity pairs are improbable in the joint histogram
  // (low pointwise mutual information, and spatially coherent, unlike noise); the finest level
  // runs again without it, with finer bins (the start is converged, the histogram can be sharper:
  // 128 bins from the start fail the wide rotations of the unit tests' small volume).
  m_OutlierVoxels = m_OutlierExcluded = 0;
  if (m_OutlierFraction > 0.0)
  {
    const OutlierMask outliers = ComputeOutlierMask(fixedImage, movingImage, m_FixedMask, transform,
                                                    m_NumberOfHistogramBins, m_OutlierFraction, m_OutlierSigmaMm);
    m_OutlierVoxels = outliers.Voxels;
    m_OutlierExcluded = outliers.Excluded;
    std::ostringstream s;
    if (outliers.Voxels == 0)
      s << "register: outlier rejection skipped (the fixed volume is too thin or its mask maps outside the moving one)";
    else
      s << "register: outlier rejection: " << outliers.Excluded << " of " << outliers.Voxels
      << " fixed-mask voxels excluded (smoothed pointwise mutual information in the lowest " << 100.0 * m_OutlierFraction
      << "%; mean " << std::setprecision(3) << outliers.MeanPMI << ", excluded " << outliers.MeanExcludedPMI << ")";
    this->Log(s.str());
    if (outliers.Excluded > 0 && outliers.Mask.InsideFraction > 0.0)
    {
      const unsigned int last = static_cast<unsigned int>(m_ShrinkFactors.size()) - 1;
      this->Optimise(fixedImage, movingImage, transform, outliers.Mask, { m_ShrinkFactors[last] },
                     { m_SmoothingSigmasMm[last] }, m_LearningRate / static_cast<double>(1u << last),
                     m_OutlierBins);
    }
  }

  m_Transform = TransformType::New();
  m_Transform->SetFixedParameters(transform->GetFixedParameters());
  m_Transform->SetParameters(transform->GetParameters());
  m_FinalMetricValue = m_LevelReports.empty() ? 0.0 : m_LevelReports.back().Metric;
}

void
RigidRegistration::Optimise(const VolumeType * fixedImage, const VolumeType * movingImage, TransformType * transform,
                            const ForegroundMask & mask, const std::vector<unsigned int> & shrinkFactors,
                            const std::vector<double> & sigmasMm, double learningRate, unsigned int bins)
{
  auto metric = MetricType::New();
  metric->SetNumberOfHistogramBins(bins);
  metric->SetUseMovingImageGradientFilter(false);
  metric->SetUseFixedImageGradientFilter(false);
  metric->SetMovingInterpolator(itk::LinearInterpolateImageFunction<VolumeType, double>::New());
  metric->SetFixedImageMask(mask.Object);
  if (m_MovingMaskImage)
    metric->SetMovingImageMask(m_MovingMask.Object);

  auto scales = itk::RegistrationParameterScalesFromPhysicalShift<MetricType>::New();
  scales->SetMetric(metric);

  auto optimizer = OptimizerType::New();
  optimizer->SetLearningRate(learningRate);
  optimizer->SetMinimumStepLength(m_MinimumStepLength);
  optimizer->SetRelaxationFactor(0.5);
  optimizer->SetNumberOfIterations(m_NumberOfIterations);
  optimizer->SetGradientMagnitudeTolerance(1e-8);
  optimizer->SetScalesEstimator(scales);
  optimizer->SetDoEstimateLearningRateOnce(false);
  optimizer->SetDoEstimateLearningRateAtEachIteration(false);
  optimizer->SetReturnBestParametersAndValue(true);

  auto registration = RegistrationType::New();
  registration->SetFixedImage(fixedImage);
  registration->SetMovingImage(movingImage);
  registration->SetMetric(metric);
  registration->SetOptimizer(optimizer);
  registration->SetInitialTransform(transform);
  registration->InPlaceOn();

  const unsigned int levels = static_cast<unsigned int>(shrinkFactors.size());
  RegistrationType::ShrinkFactorsArrayType shrink(levels);
  RegistrationType::SmoothingSigmasArrayType sigmas(levels);
  RegistrationType::MetricSamplingPercentageArrayType percentages(levels);
  std::vector<double> percentList;
  const double voxels = static_cast<double>(m_FixedImage->GetLargestPossibleRegion().GetNumberOfPixels());
  for (unsigned int l = 0; l < levels; ++l)
  {
    shrink[l] = std::max(1u, shrinkFactors[l]);
    sigmas[l] = sigmasMm[l];
    const double f = static_cast<double>(shrink[l]);
    // The random points are drawn over the whole (shrunk) fixed domain and those outside the
    // fixed mask dropped: draw enough for SamplesPerLevel inside.
    percentages[l] = std::min(
      1.0, static_cast<double>(m_SamplesPerLevel) / std::max(1.0, mask.InsideFraction * voxels / (f * f * f)));
    percentList.push_back(percentages[l]);
  }
  registration->SetNumberOfLevels(levels);
  registration->SetShrinkFactorsPerLevel(shrink);
  registration->SetSmoothingSigmasPerLevel(sigmas);
  registration->SetSmoothingSigmasAreSpecifiedInPhysicalUnits(true);
  registration->SetMetricSamplingStrategy(RegistrationType::MetricSamplingStrategyEnum::RANDOM);
  registration->SetMetricSamplingPercentagePerLevel(percentages);
  registration->MetricSamplingReinitializeSeed(m_RandomSeed);

  auto observer = LevelObserver::New();
  observer->Optimizer = optimizer;
  observer->LearningRate = learningRate;
  observer->Shrink = shrinkFactors;
  observer->Sigmas = sigmasMm;
  observer->Percentages = percentList;
  observer->Reports = &m_LevelReports;
  observer->Logger = [this](const std::string & line) { this->Log(line); };
  registration->AddObserver(itk::MultiResolutionIterationEvent(), observer);

  registration->Update();
  observer->CloseLevel();

  transform->SetParameters(registration->GetTransform()->GetParameters());
}

void
RigidRegistration::SearchRotations(const VolumeType * fixedImage, const VolumeType * movingImage)
{
  // The metric on a fixed set of points of the fixed mask (random, seeded), at full resolution
  // (the PET is smooth already; the points are what makes the metric cheap).
  auto metric = MetricType::New();
  metric->SetNumberOfHistogramBins(m_NumberOfHistogramBins);
  metric->SetUseMovingImageGradientFilter(false);
  metric->SetUseFixedImageGradientFilter(false);
  metric->SetMovingInterpolator(itk::LinearInterpolateImageFunction<VolumeType, double>::New());
  metric->SetFixedImage(fixedImage);
  metric->SetMovingImage(movingImage);
  metric->SetFixedImageMask(m_FixedMask.Object);
  using PointSetType = MetricType::FixedSampledPointSetType;
  auto points = PointSetType::New();
  {
    std::mt19937 random(static_cast<std::mt19937::result_type>(m_RandomSeed));
    const auto region = fixedImage->GetLargestPossibleRegion();
    std::uniform_int_distribution<long> axis[3] = {
      std::uniform_int_distribution<long>(0, static_cast<long>(region.GetSize(0)) - 1),
      std::uniform_int_distribution<long>(0, static_cast<long>(region.GetSize(1)) - 1),
      std::uniform_int_distribution<long>(0, static_cast<long>(region.GetSize(2)) - 1)
    };
    unsigned long n = 0;
    for (unsigned long tries = 0; n < kRotationSearchSamples && tries < 100 * kRotationSearchSamples; ++tries)
    {
      VolumeType::IndexType i;
      for (unsigned int a = 0; a < 3; ++a)
        i[a] = region.GetIndex(a) + axis[a](random);
      VolumeType::PointType x;
      fixedImage->TransformIndexToPhysicalPoint(i, x);
      if (m_FixedMask.Object->IsInsideInWorldSpace(x))
        points->SetPoint(n++, x);
    }
  }
  metric->SetFixedSampledPointSet(points);
  metric->SetUseSampledPointSet(true);
  auto candidate = TransformType::New();
  candidate->SetFixedParameters(m_InitialTransform->GetFixedParameters());
  candidate->SetParameters(m_InitialTransform->GetParameters());
  metric->SetMovingTransform(candidate);
  metric->Initialize();
  m_InitialMetricValue = metric->GetValue();

  const double step = kRotationSearchStepDegrees * std::acos(-1.0) / 180.0;
  double best = m_InitialMetricValue;
  TransformType::VersorType bestVersor = m_InitialTransform->GetVersor();
  m_RotationSearchDegrees = { 0.0, 0.0, 0.0 };
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
      {
        if (x == 0 && y == 0 && z == 0)
          continue;
        TransformType::VersorType vx, vy, vz;
        vx.SetRotationAroundX(x * step);
        vy.SetRotationAroundY(y * step);
        vz.SetRotationAroundZ(z * step);
        const auto v = vz * vy * vx * m_InitialTransform->GetVersor();
        candidate->SetRotation(v);
        const double value = metric->GetValue();
        if (value < best)
        {
          best = value;
          bestVersor = v;
          m_RotationSearchDegrees = { x * kRotationSearchStepDegrees,
                                      y * kRotationSearchStepDegrees,
                                      z * kRotationSearchStepDegrees };
        }
      }
  // Kept only when clearly better: the start, from the foreground moments, is right for the
  // small misalignments of a scan pair and the optimiser takes it from there.
  m_RotationSearchUsed = best < m_InitialMetricValue - kRotationSearchMargin * std::abs(m_InitialMetricValue);
  m_RotationSearchBestValue = best;
  std::ostringstream s;
  s << std::setprecision(5) << "register: rotation search (26 rotations of " << kRotationSearchStepDegrees
    << " deg steps, " << points->GetNumberOfPoints() << " points): start " << m_InitialMetricValue
    << ", best " << best << " at (" << m_RotationSearchDegrees[0] << ", " << m_RotationSearchDegrees[1]
    << ", " << m_RotationSearchDegrees[2] << ") deg, " << (m_RotationSearchUsed ? "taken" : "start kept");
  this->Log(s.str());
  if (m_RotationSearchUsed)
  {
    m_InitialTransform->SetRotation(bestVersor);
    m_Initialization += " + rotation search";
  }
  else
  {
    m_RotationSearchDegrees = { 0.0, 0.0, 0.0 };
  }
}

void
RigidRegistration::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfHistogramBins: " << m_NumberOfHistogramBins << "\n";
  os << indent << "RandomSeed: " << m_RandomSeed << "\n";
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << "\n";
  os << indent << "LearningRate: " << m_LearningRate << "\n";
  os << indent << "MinimumStepLength: " << m_MinimumStepLength << "\n";
  os << indent << "SamplesPerLevel: " << m_SamplesPerLevel << "\n";
  os << indent << "FixedFWHMMm: " << m_FixedFWHMMm << "\n";
  os << indent << "OutlierFraction: " << m_OutlierFraction << ", OutlierSigmaMm: " << m_OutlierSigmaMm
     << ", OutlierBins: " << m_OutlierBins << "\n";
  os << indent << "Initialization: " << m_Initialization << "\n";
  os << indent << "FinalMetricValue: " << m_FinalMetricValue << "\n";
}

} // namespace depvr
