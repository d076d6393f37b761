#ifndef depvrRigidRegistration_h
#define depvrRigidRegistration_h

#include "depvrForegroundMask.h"
#include "depvrImageTypes.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkVersorRigid3DTransform.h"
#include <array>
#include <functional>
#include <string>
#include <vector>

namespace depvr
{
/** \class RigidRegistration
 * \brief Rigid multi-modal registration of a moving volume (PET) to a fixed volume (MRI) by
 * Mattes mutual information, with ITK's registration v4 framework.
 *
 * The transform T maps fixed points to moving points (ITK's resampling convention, the
 * reference point -> dependent point transform of `depvr render --transform`). It is a
 * VersorRigid3DTransform about the centre of mass of the fixed foreground. Masks (ForegroundMask):
 * the foreground of each volume above its background estimate (EstimateBackground), dilated by a
 * cell of about 4 mm, or a mask given; the metric samples only the fixed mask. The initialisation
 * matches the centres of mass of the two foregrounds (background noise, which covers most of a
 * reconstructed PET's field of view, cannot pull them), then a coarse search evaluates the metric
 * at 26 rotations of 20 degrees about each axis and takes the best when it beats the start by 2%.
 * The optimisation is a RegularStepGradientDescentOptimizerv4 over a multi-resolution pyramid
 * (default shrink factors 4, 2, 1 with Gaussian smoothing sigmas 2, 1, 0 mm), with parameter
 * scales from physical shifts (a unit step moves voxels by about a millimetre); each level stops
 * when it has converged (the step, halved at every reversal of the gradient, falls below
 * MinimumStepLength) or at NumberOfIterations. Then the outlier rejection (ComputeOutlierMask,
 * OutlierFraction) leaves out the fixed-mask regions of lowest smoothed pointwise mutual
 * information at the result (a hypometabolic lobe, whose uptake does not follow the fixed image's
 * classes, pulls the optimum) and runs the finest level again with OutlierBins bins. The metric samples a fixed random subset of the
 * fixed mask with a fixed seed: the same inputs give the same transform, bit for bit, on every
 * run with one thread; with more, its last digits (about 1e-13 mm) vary from run to run (ITK's
 * Mattes metric sums its per-thread derivative buffers in the order the threads finish).
 *
 * Inputs: FixedImage (the reference, e.g. MRI) and MovingImage (the dependent, e.g. PET), float
 * volumes in LPS mm; optional FixedMaskImage and MovingMaskImage. Output: GetTransform() (fixed
 * point -> moving point) and the reports below. Parameters (defaults in the k...Default constants):
 * NumberOfHistogramBins 50, RandomSeed 20240917, NumberOfIterations 200 per level, LearningRate 2,
 * MinimumStepLength 1e-3, SamplesPerLevel 60000, shrink factors 4, 2, 1, smoothing sigmas 2, 1,
 * 0 mm, RotationSearch on, OutlierFraction 0.1, OutlierSigmaMm 4, OutlierBins 128.
 * \code
 * auto registration = depvr::RigidRegistration::New();
 * registration->SetFixedImage(mri);
 * registration->SetMovingImage(pet);
 * registration->SetLogger([](const std::string & line) { std::cerr << line << std::endl; });
 * registration->Update();
 * const depvr::RigidRegistration::TransformType * t = registration->GetTransform();
 * \endcode
 * \ingroup depvrRegistration
 * \sa ResampleVolume, ComputeTargetRegistrationError
 */
class RigidRegistration : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(RigidRegistration);
  using Self = RigidRegistration;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(RigidRegistration, itk::Object);

  /** The rigid transform estimated: a versor rotation about a centre and a translation (mm). */
  using TransformType = itk::VersorRigid3DTransform<double>;

  /** Default histogram bins of the Mattes metric (50). */
  static constexpr unsigned int kHistogramBinsDefault = 50;
  /** Default seed of the metric's sampling (20240917). */
  static constexpr int kRandomSeedDefault = 20240917;
  /** Default maximum optimiser iterations per level (200). */
  static constexpr unsigned int kIterationsDefault = 200;
  /** Initial step length in scaled parameter units (about mm of voxel shift) at the coarsest level;
   * halved at each finer level. */
  static constexpr double kLearningRateDefault = 2.0;
  /** Default minimum step length in scaled parameter units (1e-3): a level has converged when the step falls below it. */
  static constexpr double kMinimumStepLengthDefault = 1e-3;
  /** Default FWHM, in mm, of the Gaussian that blurs the fixed image (an MRI) to a PET's resolution
   * before the metric compares them (6 mm, a clinical PET's): Mattes mutual information between a
   * sharp MRI and a blurred PET has its optimum off the true alignment by 0.1 to 0.2 mm
   * (docs/registration.md); at equal resolution the offset is about two thirds as large. 0 turns it off. */
  static constexpr double kFixedFWHMDefault = 6.0;
  /** Default fraction of the fixed mask excluded as outliers before the finest level runs again
   * (SetOutlierFraction; 0 turns the outlier rejection off). */
  static constexpr double kOutlierFractionDefault = 0.1;
  /** Default Gaussian sigma, in mm, of the smoothing of the pointwise mutual information that
   * decides the outliers (SetOutlierSigmaMm). */
  static constexpr double kOutlierSigmaDefault = 4.0;
  /** Default histogram bins of the finest level's run without the outliers (128). */
  static constexpr unsigned int kOutlierBinsDefault = 128;
  /** Fixed-image samples per level at most (the rest of the voxels are not visited). */
  static constexpr unsigned int kSamplesPerLevelDefault = 60000;
  /** The coarse rotation search: 26 rotations of -1, 0 or 1 steps about each axis, on this many
   * points of the fixed mask; taken when its metric beats the start's by this fraction. */
  static constexpr unsigned int kRotationSearchSamples = 20000;
  /** The search's rotation step about each axis, in degrees (20). */
  static constexpr double kRotationSearchStepDegrees = 20.0;
  /** The fraction by which the search's best metric must beat the start's to be taken (0.02). */
  static constexpr double kRotationSearchMargin = 0.02;

  /** \brief What one level of the pyramid did (GetLevelReports). */
  struct LevelReport
  {
    /** The level's shrink factor. */
    unsigned int ShrinkFactor{ 1 };
    /** The level's Gaussian smoothing sigma, in mm. */
    double SmoothingSigmaMm{ 0.0 };
    /** Optimiser iterations run at the level. */
    unsigned int Iterations{ 0 };
    /** The metric (negated Mattes mutual information) at the level's end. */
    double Metric{ 0.0 };
    /** Why the optimiser stopped, as ITK's optimiser says it. */
    std::string StopCondition;
    /** Wall-clock time of the level, in seconds. */
    double Seconds{ 0.0 };
  };

  /** The fixed volume (the reference, e.g. MRI); required. */
  itkSetConstObjectMacro(FixedImage, VolumeType);
  /** The fixed volume. */
  itkGetConstObjectMacro(FixedImage, VolumeType);
  /** The moving volume (the dependent, e.g. PET); required. */
  itkSetConstObjectMacro(MovingImage, VolumeType);
  /** The moving volume. */
  itkGetConstObjectMacro(MovingImage, VolumeType);

  /** Histogram bins of the Mattes mutual information (default kHistogramBinsDefault, 50). */
  itkSetMacro(NumberOfHistogramBins, unsigned int);
  /** Histogram bins of the Mattes mutual information. */
  itkGetConstMacro(NumberOfHistogramBins, unsigned int);
  /** Seed of the metric's random sampling of the fixed mask (default kRandomSeedDefault). */
  itkSetMacro(RandomSeed, int);
  /** Seed of the metric's random sampling. */
  itkGetConstMacro(RandomSeed, int);
  /** Maximum optimiser iterations per level (default kIterationsDefault, 200). */
  itkSetMacro(NumberOfIterations, unsigned int);
  /** Maximum optimiser iterations per level. */
  itkGetConstMacro(NumberOfIterations, unsigned int);
  /** Initial step length in scaled parameter units (about mm) at the coarsest level, halved at each finer one (default kLearningRateDefault, 2). */
  itkSetMacro(LearningRate, double);
  /** Initial step length at the coarsest level. */
  itkGetConstMacro(LearningRate, double);
  /** Step length in scaled parameter units below which a level has converged (default kMinimumStepLengthDefault, 1e-3). */
  itkSetMacro(MinimumStepLength, double);
  /** Step length below which a level has converged. */
  itkGetConstMacro(MinimumStepLength, double);
  /** Fixed-image samples per level at most (default kSamplesPerLevelDefault, 60000). */
  itkSetMacro(SamplesPerLevel, unsigned int);
  /** FWHM in mm of the Gaussian blur of the fixed image before registration (kFixedFWHMDefault; 0: none). The
   * masks, the moments and the final transform do not depend on it, only the metric's images do. */
  itkSetMacro(FixedFWHMMm, double);
  /** See SetFixedFWHMMm. */
  itkGetConstMacro(FixedFWHMMm, double);
  /** Fixed-image samples per level at most. */
  itkGetConstMacro(SamplesPerLevel, unsigned int);
  /** Outlier rejection (ComputeOutlierMask): after the last level, the fixed-mask voxels whose
   * smoothed pointwise mutual information at the result is in this lowest fraction are left out
   * and the finest level runs again (default kOutlierFractionDefault; 0: off). */
  itkSetMacro(OutlierFraction, double);
  /** See SetOutlierFraction. */
  itkGetConstMacro(OutlierFraction, double);
  /** Gaussian sigma in mm of the smoothing of the pointwise mutual information (kOutlierSigmaDefault). */
  itkSetMacro(OutlierSigmaMm, double);
  /** See SetOutlierSigmaMm. */
  itkGetConstMacro(OutlierSigmaMm, double);
  /** Histogram bins of the finest level's run without the outliers (kOutlierBinsDefault). */
  itkSetMacro(OutlierBins, unsigned int);
  /** See SetOutlierBins. */
  itkGetConstMacro(OutlierBins, unsigned int);
  /** Fixed-mask voxels the outlier rejection evaluated in the last Update (0 when it was off). */
  itkGetConstMacro(OutlierVoxels, std::size_t);
  /** Of them, those excluded from the final level. */
  itkGetConstMacro(OutlierExcluded, std::size_t);

  /** Masks (voxels above 0, on any grid): the fixed one is where the metric samples, the moving
   * one drops the samples mapped outside it; when both are given, their centres of mass
   * initialise (else those of the automatic foregrounds do). Unset: the automatic foreground
   * masks (ComputeForegroundMask), the moving one for the initialisation only. */
  itkSetConstObjectMacro(FixedMaskImage, VolumeType);
  /** The moving mask (see FixedMaskImage); unset by default. */
  itkSetConstObjectMacro(MovingMaskImage, VolumeType);
  /** Search 26 coarse rotations about the start (default on). */
  itkSetMacro(RotationSearch, bool);
  /** Whether the coarse rotation search runs. */
  itkGetConstMacro(RotationSearch, bool);

  /** Shrink factors, coarse to fine, and the Gaussian sigma (mm) of each level; equal lengths. */
  void
  SetShrinkFactors(const std::vector<unsigned int> & factors)
  {
    m_ShrinkFactors = factors;
    this->Modified();
  }
  /** Shrink factors, coarse to fine (default 4, 2, 1). */
  const std::vector<unsigned int> &
  GetShrinkFactors() const
  {
    return m_ShrinkFactors;
  }
  /** Gaussian smoothing sigma of each level in mm, coarse to fine, as many as shrink factors (default 2, 1, 0). */
  void
  SetSmoothingSigmasMm(const std::vector<double> & sigmas)
  {
    m_SmoothingSigmasMm = sigmas;
    this->Modified();
  }
  /** Gaussian smoothing sigma of each level in mm. */
  const std::vector<double> &
  GetSmoothingSigmasMm() const
  {
    return m_SmoothingSigmasMm;
  }

  /** Receives one line per event (initialisation, each level, the end): progress for stderr. */
  void
  SetLogger(std::function<void(const std::string &)> logger)
  {
    m_Logger = std::move(logger);
  }

  /** Runs the registration; throws itk::ExceptionObject for missing or unusable inputs. */
  void
  Update();

  /** The result (fixed point -> moving point). */
  const TransformType *
  GetTransform() const
  {
    return m_Transform;
  }
  /** The transform after initialisation, before optimisation. */
  const TransformType *
  GetInitialTransform() const
  {
    return m_InitialTransform;
  }
  /** The fixed mask used by the last Update. */
  const ForegroundMask &
  GetFixedMask() const
  {
    return m_FixedMask;
  }
  /** The moving mask used by the last Update. */
  const ForegroundMask &
  GetMovingMask() const
  {
    return m_MovingMask;
  }
  /** The metric at the initialisation (rotation search points) and the search's result. */
  itkGetConstMacro(InitialMetricValue, double);
  /** The best metric the rotation search found. */
  itkGetConstMacro(RotationSearchBestValue, double);
  /** Whether the search's best rotation was taken. */
  itkGetConstMacro(RotationSearchUsed, bool);
  /** The search's best rotation about x, y and z (LPS), in degrees (multiples of kRotationSearchStepDegrees). */
  const std::array<double, 3> &
  GetRotationSearchDegrees() const
  {
    return m_RotationSearchDegrees;
  }
  /** "foreground moments", then " + rotation search" when that was taken. */
  itkGetStringMacro(Initialization);
  /** Mattes mutual information (negated, lower is better) at the end of the finest level. */
  itkGetConstMacro(FinalMetricValue, double);
  /** NaN and +-Inf voxels of the last Update's inputs: they read as the image's smallest finite
   * value (its background, usually), since the metric and the moments cannot take them. */
  itkGetConstMacro(FixedNonFiniteVoxels, std::size_t);
  /** NaN and +-Inf voxels of the last Update's moving volume. */
  itkGetConstMacro(MovingNonFiniteVoxels, std::size_t);
  /** One report per level of the last Update, coarse to fine. */
  const std::vector<LevelReport> &
  GetLevelReports() const
  {
    return m_LevelReports;
  }

protected:
  RigidRegistration();
  ~RigidRegistration() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  void
  Log(const std::string & line) const
  {
    if (m_Logger)
      m_Logger(line);
  }

  void
  SearchRotations(const VolumeType * fixedImage, const VolumeType * movingImage);
  /** Runs the pyramid of shrinkFactors/sigmasMm from transform (updated in place) on mask's samples;
   * appends one LevelReport per level. */
  void
  Optimise(const VolumeType * fixedImage, const VolumeType * movingImage, TransformType * transform,
           const ForegroundMask & mask, const std::vector<unsigned int> & shrinkFactors,
           const std::vector<double> & sigmasMm, double learningRate, unsigned int bins);

  VolumeType::ConstPointer m_FixedImage;
  VolumeType::ConstPointer m_FixedMaskImage;
  VolumeType::ConstPointer m_MovingMaskImage;
  bool m_RotationSearch{ true };
  ForegroundMask m_FixedMask;
  ForegroundMask m_MovingMask;
  double m_InitialMetricValue{ 0.0 };
  double m_RotationSearchBestValue{ 0.0 };
  bool m_RotationSearchUsed{ false };
  std::array<double, 3> m_RotationSearchDegrees{ { 0.0, 0.0, 0.0 } };
  VolumeType::ConstPointer m_MovingImage;
  unsigned int m_NumberOfHistogramBins{ kHistogramBinsDefault };
  int m_RandomSeed{ kRandomSeedDefault };
  unsigned int m_NumberOfIterations{ kIterationsDefault };
  double m_LearningRate{ kLearningRateDefault };
  double m_MinimumStepLength{ kMinimumStepLengthDefault };
  unsigned int m_SamplesPerLevel{ kSamplesPerLevelDefault };
  double m_FixedFWHMMm{ kFixedFWHMDefault };
  double m_OutlierFraction{ kOutlierFractionDefault };
  double m_OutlierSigmaMm{ kOutlierSigmaDefault };
  unsigned int m_OutlierBins{ kOutlierBinsDefault };
  std::size_t m_OutlierVoxels{ 0 };
  std::size_t m_OutlierExcluded{ 0 };
  std::vector<unsigned int> m_ShrinkFactors{ 4, 2, 1 };
  std::vector<double> m_SmoothingSigmasMm{ 2.0, 1.0, 0.0 };
  std::function<void(const std::string &)> m_Logger;

  TransformType::Pointer m_Transform;
  TransformType::Pointer m_InitialTransform;
  std::string m_Initialization;
  double m_FinalMetricValue{ 0.0 };
  std::size_t m_FixedNonFiniteVoxels{ 0 };
  std::size_t m_MovingNonFiniteVoxels{ 0 };
  std::vector<LevelReport> m_LevelReports;
};

} // namespace depvr

#endif
