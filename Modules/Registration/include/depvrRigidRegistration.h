#ifndef depvrRigidRegistration_h
#define depvrRigidRegistration_h

#include "depvrImageTypes.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkVersorRigid3DTransform.h"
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
 * VersorRigid3DTransform about the fixed volume's centre, initialised from the images' geometry
 * (centres of the two domains) and then from their moments (centres of mass, when both images
 * have mass). The optimisation is a RegularStepGradientDescentOptimizerv4 over a multi-resolution
 * pyramid (default shrink factors 4, 2, 1 with Gaussian smoothing sigmas 2, 1, 0 mm), with
 * parameter scales from physical shifts (a unit step moves voxels by about a millimetre), so
 * rotations and translations are balanced. The metric samples a fixed random subset of the fixed
 * voxels with a fixed seed: the same inputs give the same transform on every run (for a given
 * number of threads; the per-thread joint histograms are summed in a fixed order).
 *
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

  using TransformType = itk::VersorRigid3DTransform<double>;

  static constexpr unsigned int kHistogramBinsDefault = 50;
  static constexpr int kRandomSeedDefault = 20240917;
  static constexpr unsigned int kIterationsDefault = 200;
  /** Initial step length in scaled parameter units (about mm of voxel shift) at the coarsest level;
   * halved at each finer level. */
  static constexpr double kLearningRateDefault = 2.0;
  static constexpr double kMinimumStepLengthDefault = 1e-3;
  /** Fixed-image samples per level at most (the rest of the voxels are not visited). */
  static constexpr unsigned int kSamplesPerLevelDefault = 60000;

  struct LevelReport
  {
    unsigned int ShrinkFactor{ 1 };
    double SmoothingSigmaMm{ 0.0 };
    unsigned int Iterations{ 0 };
    double Metric{ 0.0 };
    std::string StopCondition;
    double Seconds{ 0.0 };
  };

  itkSetConstObjectMacro(FixedImage, VolumeType);
  itkGetConstObjectMacro(FixedImage, VolumeType);
  itkSetConstObjectMacro(MovingImage, VolumeType);
  itkGetConstObjectMacro(MovingImage, VolumeType);

  itkSetMacro(NumberOfHistogramBins, unsigned int);
  itkGetConstMacro(NumberOfHistogramBins, unsigned int);
  itkSetMacro(RandomSeed, int);
  itkGetConstMacro(RandomSeed, int);
  /** Maximum optimiser iterations per level. */
  itkSetMacro(NumberOfIterations, unsigned int);
  itkGetConstMacro(NumberOfIterations, unsigned int);
  itkSetMacro(LearningRate, double);
  itkGetConstMacro(LearningRate, double);
  itkSetMacro(MinimumStepLength, double);
  itkGetConstMacro(MinimumStepLength, double);
  itkSetMacro(SamplesPerLevel, unsigned int);
  itkGetConstMacro(SamplesPerLevel, unsigned int);

  /** Shrink factors, coarse to fine, and the Gaussian sigma (mm) of each level; equal lengths. */
  void
  SetShrinkFactors(const std::vector<unsigned int> & factors)
  {
    m_ShrinkFactors = factors;
    this->Modified();
  }
  const std::vector<unsigned int> &
  GetShrinkFactors() const
  {
    return m_ShrinkFactors;
  }
  void
  SetSmoothingSigmasMm(const std::vector<double> & sigmas)
  {
    m_SmoothingSigmasMm = sigmas;
    this->Modified();
  }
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
  /** "geometry" or "moments": which initialisation was kept. */
  itkGetStringMacro(Initialization);
  /** Mattes mutual information (negated, lower is better) at the end of the finest level. */
  itkGetConstMacro(FinalMetricValue, double);
  /** NaN and +-Inf voxels of the last Update's inputs: they read as the image's smallest finite
   * value (its background, usually), since the metric and the moments cannot take them. */
  itkGetConstMacro(FixedNonFiniteVoxels, std::size_t);
  itkGetConstMacro(MovingNonFiniteVoxels, std::size_t);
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

  VolumeType::ConstPointer m_FixedImage;
  VolumeType::ConstPointer m_MovingImage;
  unsigned int m_NumberOfHistogramBins{ kHistogramBinsDefault };
  int m_RandomSeed{ kRandomSeedDefault };
  unsigned int m_NumberOfIterations{ kIterationsDefault };
  double m_LearningRate{ kLearningRateDefault };
  double m_MinimumStepLength{ kMinimumStepLengthDefault };
  unsigned int m_SamplesPerLevel{ kSamplesPerLevelDefault };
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
