#ifndef depvrSimulatedPET_h
#define depvrSimulatedPET_h

#include "depvrImageTypes.h"
#include "itkEuler3DTransform.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include <array>
#include <ostream>
#include <string>
#include <vector>

namespace depvr
{
/** \class SimulatedPETEnums
 * \brief Hemisphere of the simulated hypometabolism. */
class SimulatedPETEnums
{
public:
  enum class Side
  {
    Left, // AAL labels with odd numbers (_L), +x in LPS
    Right // even numbers (_R), -x
  };
};
std::ostream &
operator<<(std::ostream & os, SimulatedPETEnums::Side side);

/** \class SimulatedPET
 * \brief A simulated FDG-PET built from a brain-extracted T1 MRI and the AAL atlas in the same
 * space (mricron-data's ch2bet.nii.gz and aal.nii.gz), misaligned by a known rigid transform.
 *
 * Uptake on the MRI grid (arbitrary units, grey matter 10): each brain voxel (MRI > 0) is a
 * mixture of CSF, grey and white matter whose fractions follow the T1 intensity piecewise
 * linearly between three anchors taken from percentiles of the non-zero T1 voxels (CSF P1, grey
 * matter P35, white matter P90; T1 contrast: CSF dark, white matter bright). Grey-matter uptake
 * comes from the AAL label: cortex kCortexUptake, deep grey nuclei (caudate, putamen, pallidum,
 * thalamus, labels 71-78) kDeepGreyUptake, cerebellum and vermis (91-116) kCerebellumUptake,
 * unlabelled brain kCortexUptake; white matter kWhiteMatterUptake, CSF kCSFUptake. The lateral
 * temporal lobe of one side (AAL 81-90: superior, middle, inferior temporal gyri and poles) has
 * its grey-matter uptake multiplied by HypometabolismFactor. Two spherical hot spots of radius
 * kHotSpotRadiusMm with uptake kHotSpotUptake: a deep one at the centroid of the right putamen
 * (AAL 74) and a superficial one kHotSpotDepthMm beneath the lateral surface of the right
 * supramarginal gyrus (AAL 64). The uptake is blurred by a Gaussian of FWHMMm (scanner
 * resolution), resampled on a grid of VoxelSizeMm voxels (identity direction) covering the moved
 * MRI domain with uneven margins (a scanner's field of view is not centred on the head), through
 * the misalignment T; Gaussian noise of standard deviation
 * NoiseLevel * sqrt(v * kCortexUptake) (count statistics: relative noise falls as sqrt(v))
 * is added and negative values clipped to 0, with a fixed seed.
 *
 * T (GetTrueTransform) is an Euler3DTransform about the brain's centre of mass mapping MRI points
 * to PET points (reference point -> dependent point: the convention of `depvr register` and
 * `depvr render --transform`): the PET value at PET point q is the blurred uptake at T^-1(q).
 *
 * \sa PotsPhantom, RigidRegistration
 */
class SimulatedPET : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SimulatedPET);
  using Self = SimulatedPET;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(SimulatedPET, itk::Object);

  using TransformType = itk::Euler3DTransform<double>;
  using SideEnum = SimulatedPETEnums::Side;

  static constexpr double kCortexUptake = 10.0;
  static constexpr double kDeepGreyUptake = 11.0;
  static constexpr double kCerebellumUptake = 8.5;
  static constexpr double kWhiteMatterUptake = 3.0;
  static constexpr double kCSFUptake = 0.5;
  static constexpr double kHotSpotUptake = 22.0;
  static constexpr double kHotSpotRadiusMm = 7.0;
  static constexpr double kHotSpotDepthMm = 8.0;
  static constexpr int kDeepHotSpotLabel = 74;        // Putamen_R
  static constexpr int kSuperficialHotSpotLabel = 64; // SupraMarginal_R

  itkSetConstObjectMacro(MRI, VolumeType);
  itkGetConstObjectMacro(MRI, VolumeType);
  itkSetConstObjectMacro(Atlas, VolumeType);
  itkGetConstObjectMacro(Atlas, VolumeType);

  /** Point-spread function, full width at half maximum, mm (default 6). */
  itkSetMacro(FWHMMm, double);
  itkGetConstMacro(FWHMMm, double);
  /** PET voxel size, mm (default 2). */
  itkSetMacro(VoxelSizeMm, double);
  itkGetConstMacro(VoxelSizeMm, double);
  /** Relative noise at grey-matter uptake (default 0.08; 0 for none). */
  itkSetMacro(NoiseLevel, double);
  itkGetConstMacro(NoiseLevel, double);
  /** Noise over the whole field of view, as a reconstructed scanner image has (false, default:
   * noise only where there is uptake, negative values clipped, 0 outside the head). When true,
   * every voxel gets Gaussian noise of standard deviation
   * sqrt(NoiseLevel^2 v kCortexUptake + BackgroundNoise^2), and negative values stay. */
  itkSetMacro(ScannerNoise, bool);
  itkGetConstMacro(ScannerNoise, bool);
  itkBooleanMacro(ScannerNoise);
  /** Standard deviation of the noise outside the head with ScannerNoise, uptake units
   * (default 0.3: 3% of grey matter). */
  itkSetMacro(BackgroundNoise, double);
  itkGetConstMacro(BackgroundNoise, double);
  /** The PET grid's axes as a scanner writes them: a three-letter code of the directions its index
   * axes point to in LPS (ITK's convention: "LPS" is the identity, "RAS" flips x and y, "RSA"
   * makes the second index axis superior), then tilted by ObliqueDegrees about the first axis
   * (a gantry tilt). Default "LPS", 0. */
  void
  SetOrientation(const std::string & code);
  const std::string &
  GetOrientation() const
  {
    return m_Orientation;
  }
  itkSetMacro(ObliqueDegrees, double);
  itkGetConstMacro(ObliqueDegrees, double);
  /** Extent of the field of view along the superior axis, mm, centred on the brain (0, default:
   * the whole head with margins); a smaller one cuts the top and bottom of the head off. */
  itkSetMacro(AxialFieldOfViewMm, double);
  itkGetConstMacro(AxialFieldOfViewMm, double);
  /** Factor from uptake units to the output's (1; Bq/ml: kBecquerelPerUptake, SUV: kSUVPerUptake). */
  itkSetMacro(UnitScale, double);
  itkGetConstMacro(UnitScale, double);
  /** Grey matter (uptake 10) at 10 kBq/ml, and at SUV 8: typical FDG brain values. */
  static constexpr double kBecquerelPerUptake = 1000.0;
  static constexpr double kSUVPerUptake = 0.8;
  itkSetMacro(Seed, unsigned int);
  itkGetConstMacro(Seed, unsigned int);
  /** Grey-matter uptake factor of the hypometabolic temporal lobe (default 0.55). */
  itkSetMacro(HypometabolismFactor, double);
  itkGetConstMacro(HypometabolismFactor, double);
  itkSetEnumMacro(HypometabolismSide, SideEnum);
  itkGetEnumMacro(HypometabolismSide, SideEnum);
  /** Misalignment: rotations about x, y, z (degrees, applied z-y-x as Euler3DTransform does) and
   * translation (mm), about the brain's centre of mass. Defaults (3, -4, 5) deg, (6, -5, 4) mm. */
  void
  SetRotationDegrees(const std::array<double, 3> & r)
  {
    m_RotationDegrees = r;
    this->Modified();
  }
  const std::array<double, 3> &
  GetRotationDegrees() const
  {
    return m_RotationDegrees;
  }
  void
  SetTranslationMm(const std::array<double, 3> & t)
  {
    m_TranslationMm = t;
    this->Modified();
  }
  const std::array<double, 3> &
  GetTranslationMm() const
  {
    return m_TranslationMm;
  }

  /** A hypometabolic sphere (issue 25, the cohort's patterns): grey-matter uptake multiplied by
   * Fraction within RadiusMm of CentreMm (LPS mm, MRI space), after the temporal lobe's factor.
   * Spheres are applied in the order added; none by default. */
  struct HypometabolicSphere
  {
    itk::Point<double, 3> CentreMm;
    double RadiusMm;
    double Fraction;
  };
  void
  AddHypometabolicSphere(const HypometabolicSphere & sphere)
  {
    m_HypometabolicSpheres.push_back(sphere);
    this->Modified();
  }
  void
  ClearHypometabolicSpheres()
  {
    m_HypometabolicSpheres.clear();
    this->Modified();
  }
  const std::vector<HypometabolicSphere> &
  GetHypometabolicSpheres() const
  {
    return m_HypometabolicSpheres;
  }

  /** Dynamic frames (issue 19): the durations of consecutive frames from injection, seconds
   * (empty, default: no frames, only the static PET). Generate then also builds one volume per
   * frame on the PET grid (GetFrames) with a documented FDG-like kinetic model, at the frame's
   * mid-time t (seconds after injection):
   *   frame(t) = S * U(t) + kBloodVolume * M * Cb(t),
   *   U(t) = (1 - exp(-t / kTrappingTimeS)) / (1 - exp(-kStaticTimeS / kTrappingTimeS)),
   *   Cb(t) = kBloodPeak * exp(-t / kBloodClearanceS) + kBloodTail,
   * where S is the noise-free static PET (blurred uptake on the PET grid: the trapped tracer at
   * kStaticTimeS, so U rises to 1 there as a Patlak-like irreversible uptake) and M the blurred
   * brain mask on the same grid, clamped to [0, 1] (blood in the brain's vessels: high in the first frames, falling).
   * The noise is the static model's with the counts of the frame: standard deviations are
   * multiplied by sqrt(kStaticDurationS / duration), so a short frame is noisier than a long one
   * and a low-activity (early, or background) voxel relatively noisier; each frame's noise comes
   * from its own stream (seed, frame index). Values are then scaled by UnitScale. */
  void
  SetFrameDurations(const std::vector<double> & seconds)
  {
    m_FrameDurations = seconds;
    this->Modified();
  }
  const std::vector<double> &
  GetFrameDurations() const
  {
    return m_FrameDurations;
  }
  static constexpr double kTrappingTimeS = 1500.0;
  static constexpr double kStaticTimeS = 3000.0;     // the static scan's mid-time, 50 min
  static constexpr double kStaticDurationS = 1200.0; // and its duration: NoiseLevel's reference
  static constexpr double kBloodVolume = 0.05;       // cerebral blood volume fraction
  static constexpr double kBloodPeak = 60.0;         // uptake units
  static constexpr double kBloodClearanceS = 120.0;
  static constexpr double kBloodTail = 2.0;
  /** U(t) and Cb(t) above (t in seconds after injection). */
  static double
  TissueFraction(double t);
  static double
  BloodActivity(double t);
  /** Start and mid-time of frame k (seconds after injection: frames follow one another from 0). */
  double
  FrameStart(std::size_t k) const;
  double
  FrameMidTime(std::size_t k) const
  {
    return this->FrameStart(k) + 0.5 * m_FrameDurations[k];
  }

  /** Builds the PET; throws itk::ExceptionObject when the inputs do not share a grid or the MRI
   * has no brain. */
  void
  Generate();

  VolumeType *
  GetPET() const
  {
    return m_PET;
  }
  /** The dynamic frames (SetFrameDurations), on the PET's grid; empty without frames. */
  const std::vector<VolumeType::Pointer> &
  GetFrames() const
  {
    return m_Frames;
  }
  /** The noise-free uptake on the MRI grid, before blurring (for tests and inspection). */
  VolumeType *
  GetUptake() const
  {
    return m_Uptake;
  }
  const TransformType *
  GetTrueTransform() const
  {
    return m_TrueTransform;
  }
  /** Hot-spot centres, LPS mm in MRI space. */
  const itk::Point<double, 3> &
  GetDeepHotSpot() const
  {
    return m_DeepHotSpot;
  }
  const itk::Point<double, 3> &
  GetSuperficialHotSpot() const
  {
    return m_SuperficialHotSpot;
  }

  /** AAL label groups of the model. */
  static bool
  IsLateralTemporal(int label)
  {
    return label >= 81 && label <= 90;
  }
  static bool
  IsDeepGrey(int label)
  {
    return label >= 71 && label <= 78;
  }
  static bool
  IsCerebellar(int label)
  {
    return label >= 91 && label <= 116;
  }
  static bool
  IsOnSide(int label, SideEnum side)
  {
    return label > 0 && label <= 108 && ((label % 2 == 1) == (side == SideEnum::Left));
  }

protected:
  SimulatedPET();
  ~SimulatedPET() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  /** The PET grid's direction cosines: the orientation code's axes, tilted. */
  VolumeType::DirectionType
  GridDirection() const;

  VolumeType::ConstPointer m_MRI;
  VolumeType::ConstPointer m_Atlas;
  double m_FWHMMm{ 6.0 };
  double m_VoxelSizeMm{ 2.0 };
  double m_NoiseLevel{ 0.08 };
  bool m_ScannerNoise{ false };
  double m_BackgroundNoise{ 0.3 };
  std::string m_Orientation{ "LPS" };
  double m_ObliqueDegrees{ 0.0 };
  double m_AxialFieldOfViewMm{ 0.0 };
  double m_UnitScale{ 1.0 };
  unsigned int m_Seed{ 1 };
  double m_HypometabolismFactor{ 0.55 };
  SideEnum m_HypometabolismSide{ SideEnum::Left };
  std::array<double, 3> m_RotationDegrees{ { 3.0, -4.0, 5.0 } };
  std::array<double, 3> m_TranslationMm{ { 6.0, -5.0, 4.0 } };
  std::vector<HypometabolicSphere> m_HypometabolicSpheres;
  std::vector<double> m_FrameDurations;
  std::vector<VolumeType::Pointer> m_Frames;

  VolumeType::Pointer m_PET;
  VolumeType::Pointer m_Uptake;
  TransformType::Pointer m_TrueTransform;
  itk::Point<double, 3> m_DeepHotSpot;
  itk::Point<double, 3> m_SuperficialHotSpot;
};

} // namespace depvr

#endif
