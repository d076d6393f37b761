#include "depvrSimulatedPET.h"

#include "depvrVolumeStatistics.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace depvr
{
namespace
{
constexpr double kDegree = 3.14159265358979323846 / 180.0;
}

std::ostream &
operator<<(std::ostream & os, SimulatedPETEnums::Side side)
{
  return os << (side == SimulatedPETEnums::Side::Left ? "left" : "right");
}

SimulatedPET::SimulatedPET() = default;

namespace
{
/** Piecewise-linear tissue fractions (CSF, grey, white) of a T1 value between three anchors. */
void
TissueFractions(double t1, double csf, double grey, double white, double & fCSF, double & fGrey, double & fWhite)
{
  fCSF = fGrey = fWhite = 0.0;
  if (t1 <= csf)
    fCSF = 1.0;
  else if (t1 < grey)
  {
    fGrey = (t1 - csf) / (grey - csf);
    fCSF = 1.0 - fGrey;
  }
  else if (t1 < white)
  {
    fWhite = (t1 - grey) / (white - grey);
    fGrey = 1.0 - fWhite;
  }
  else
    fWhite = 1.0;
}
} // namespace

void
SimulatedPET::Generate()
{
  if (!m_MRI || !m_Atlas)
  {
    itkExceptionMacro("SimulatedPET needs an MRI and an atlas");
  }
  const auto region = m_MRI->GetLargestPossibleRegion();
  if (m_Atlas->GetLargestPossibleRegion().GetSize() != region.GetSize() ||
      m_Atlas->GetOrigin().EuclideanDistanceTo(m_MRI->GetOrigin()) > 1e-3 ||
      (m_Atlas->GetSpacing() - m_MRI->GetSpacing()).GetNorm() > 1e-4)
  {
    itkExceptionMacro("the atlas must be on the MRI's grid (same size, spacing and origin)");
  }
  if (!(m_FWHMMm >= 0.0) || !(m_VoxelSizeMm > 0.0) || !(m_NoiseLevel >= 0.0))
  {
    itkExceptionMacro("FWHM, voxel size and noise level must be non-negative (voxel size positive)");
  }

  // Tissue anchors from the T1 histogram of the brain.
  const auto p = NonZeroPercentiles(m_MRI, { 1.0, 35.0, 90.0 });
  const double csf = p[0], grey = std::max(p[1], csf + 1e-6), white = std::max(p[2], grey + 1e-6);

  // Brain centre of mass, label centroids, and the lateral-most voxel of the superficial label.
  itk::Vector<double, 3> com, deep;
  com.Fill(0.0);
  deep.Fill(0.0);
  std::size_t brainVoxels = 0, deepVoxels = 0;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(m_MRI, region); !it.IsAtEnd(); ++it)
  {
    if (!(it.Get() > 0.0f))
      continue;
    VolumeType::PointType x;
    m_MRI->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    com += x.GetVectorFromOrigin();
    ++brainVoxels;
    if (static_cast<int>(std::lround(m_Atlas->GetPixel(it.GetIndex()))) == kDeepHotSpotLabel)
    {
      deep += x.GetVectorFromOrigin();
      ++deepVoxels;
    }
  }
  if (brainVoxels == 0 || deepVoxels == 0)
  {
    itkExceptionMacro("the MRI has no brain (no voxel > 0) or the atlas lacks AAL label " << kDeepHotSpotLabel);
  }
  com /= static_cast<double>(brainVoxels);
  deep /= static_cast<double>(deepVoxels);
  itk::Point<double, 3> centre;
  centre.Fill(0.0);
  centre += com;
  m_DeepHotSpot.Fill(0.0);
  m_DeepHotSpot += deep;
  double lateral = std::numeric_limits<double>::infinity();
  itk::Point<double, 3> surface = centre;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(m_Atlas, region); !it.IsAtEnd(); ++it)
  {
    if (static_cast<int>(std::lround(it.Get())) != kSuperficialHotSpotLabel || !(m_MRI->GetPixel(it.GetIndex()) > 0))
      continue;
    VolumeType::PointType x;
    m_Atlas->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    if (x[0] < lateral) // right is -x in LPS
    {
      lateral = x[0];
      surface = x;
    }
  }
  if (!std::isfinite(lateral))
  {
    itkExceptionMacro("the atlas lacks AAL label " << kSuperficialHotSpotLabel);
  }
  itk::Vector<double, 3> inward = centre - surface;
  inward.Normalize();
  m_SuperficialHotSpot = surface + inward * kHotSpotDepthMm;

  // Uptake on the MRI grid.
  m_Uptake = VolumeType::New();
  m_Uptake->CopyInformation(m_MRI);
  m_Uptake->SetRegions(region);
  m_Uptake->Allocate();
  for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(m_MRI, region); !it.IsAtEnd(); ++it)
  {
    const double t1 = it.Get();
    double v = 0.0;
    if (t1 > 0.0)
    {
      const int label = static_cast<int>(std::lround(m_Atlas->GetPixel(it.GetIndex())));
      double greyUptake = kCortexUptake;
      if (IsDeepGrey(label))
        greyUptake = kDeepGreyUptake;
      else if (IsCerebellar(label))
        greyUptake = kCerebellumUptake;
      if (IsLateralTemporal(label) && IsOnSide(label, m_HypometabolismSide))
        greyUptake *= m_HypometabolismFactor;
      VolumeType::PointType x;
      m_MRI->TransformIndexToPhysicalPoint(it.GetIndex(), x);
      for (const auto & sphere : m_HypometabolicSpheres)
      {
        if (x.EuclideanDistanceTo(sphere.CentreMm) <= sphere.RadiusMm)
          greyUptake *= sphere.Fraction;
      }
      double fCSF, fGrey, fWhite;
      TissueFractions(t1, csf, grey, white, fCSF, fGrey, fWhite);
      v = fCSF * kCSFUptake + fGrey * greyUptake + fWhite * kWhiteMatterUptake;
      for (const auto & spot : { m_DeepHotSpot, m_SuperficialHotSpot })
      {
        if (x.EuclideanDistanceTo(spot) <= kHotSpotRadiusMm)
          v = std::max(v, kHotSpotUptake);
      }
    }
    m_Uptake->SetPixel(it.GetIndex(), static_cast<float>(v));
  }

  // Scanner resolution.
  const auto blurOf = [this](const VolumeType::Pointer & image) {
    VolumeType::Pointer blurred = image;
    if (m_FWHMMm > 0.0)
    {
      auto blur = itk::SmoothingRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
      blur->SetInput(image);
      blur->SetSigma(m_FWHMMm / (2.0 * std::sqrt(2.0 * std::log(2.0)))); // physical units
      blur->Update();
      blurred = blur->GetOutput();
      blurred->DisconnectPipeline();
    }
    return blurred;
  };
  const VolumeType::Pointer blurred = blurOf(m_Uptake);

  // The misalignment and the PET grid around the moved MRI domain.
  m_TrueTransform = TransformType::New();
  m_TrueTransform->SetCenter(centre);
  m_TrueTransform->SetRotation(m_RotationDegrees[0] * kDegree, m_RotationDegrees[1] * kDegree,
                               m_RotationDegrees[2] * kDegree);
  TransformType::OutputVectorType t;
  for (int a = 0; a < 3; ++a)
    t[a] = m_TranslationMm[a];
  m_TrueTransform->SetTranslation(t);
  auto inverse = TransformType::New();
  m_TrueTransform->GetInverse(inverse);

  // The PET grid's axes (SetOrientation, ObliqueDegrees) and the box of the moved MRI domain in
  // their coordinates.
  const VolumeType::DirectionType direction = GridDirection();
  const auto axes = direction.GetTranspose(); // world -> grid coordinates (orthonormal)
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = std::numeric_limits<double>::infinity();
    hi[a] = -std::numeric_limits<double>::infinity();
  }
  const auto size = region.GetSize();
  for (int corner = 0; corner < 8; ++corner)
  {
    VolumeType::IndexType index;
    for (int a = 0; a < 3; ++a)
      index[a] = region.GetIndex(a) + ((corner >> a) & 1 ? static_cast<long>(size[a]) - 1 : 0);
    VolumeType::PointType x;
    m_MRI->TransformIndexToPhysicalPoint(index, x);
    const auto q = m_TrueTransform->TransformPoint(x);
    for (int a = 0; a < 3; ++a)
    {
      double g = 0.0;
      for (int k = 0; k < 3; ++k)
        g += axes(a, k) * q[k];
      lo[a] = std::min(lo[a], g);
      hi[a] = std::max(hi[a], g);
    }
  }
  // A field of view larger than the head and not centred on it (more below, towards the neck),
  // so that neither the geometry nor the moments alone explain the misalignment. The margins are
  // the world axes' (x, y, z), given to the grid axis nearest each.
  const double marginLow[3] = { 10.0, 16.0, 30.0 }, marginHigh[3] = { 18.0, 8.0, 6.0 };
  for (int a = 0; a < 3; ++a)
  {
    int w = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(direction(k, a)) > std::abs(direction(w, a)))
        w = k;
    const bool positive = direction(w, a) > 0.0;
    lo[a] -= positive ? marginLow[w] : marginHigh[w];
    hi[a] += positive ? marginHigh[w] : marginLow[w];
    if (w == 2 && m_AxialFieldOfViewMm > 0.0)
    {
      // A scanner's axial field of view shorter than the head: centred on the brain's box.
      const double middle = 0.5 * (lo[a] + hi[a] + (positive ? 1.0 : -1.0) * (marginLow[2] - marginHigh[2]));
      lo[a] = std::max(lo[a], middle - 0.5 * m_AxialFieldOfViewMm);
      hi[a] = std::min(hi[a], middle + 0.5 * m_AxialFieldOfViewMm);
    }
  }
  VolumeType::SizeType petSize;
  VolumeType::PointType petOrigin;
  for (int a = 0; a < 3; ++a)
  {
    petSize[a] = static_cast<itk::SizeValueType>(std::ceil((hi[a] - lo[a]) / m_VoxelSizeMm)) + 1;
  }
  for (int k = 0; k < 3; ++k)
  {
    petOrigin[k] = 0.0;
    for (int a = 0; a < 3; ++a)
      petOrigin[k] += direction(k, a) * lo[a];
  }
  VolumeType::SpacingType petSpacing;
  petSpacing.Fill(m_VoxelSizeMm);

  const auto onPETGrid = [&](const VolumeType::Pointer & image) {
    auto resample = itk::ResampleImageFilter<VolumeType, VolumeType, double>::New();
    resample->SetInput(image);
    resample->SetTransform(inverse); // PET point -> MRI point
    resample->SetInterpolator(itk::LinearInterpolateImageFunction<VolumeType, double>::New());
    resample->SetSize(petSize);
    resample->SetOutputOrigin(petOrigin);
    resample->SetOutputSpacing(petSpacing);
    resample->SetOutputDirection(direction);
    resample->SetDefaultPixelValue(0.0f);
    resample->Update();
    VolumeType::Pointer out = resample->GetOutput();
    out->DisconnectPipeline();
    return out;
  };
  m_PET = onPETGrid(blurred);
  const std::size_t n = m_PET->GetLargestPossibleRegion().GetNumberOfPixels();

  // Noise of a frame whose counts are `countScale` times the static scan's: standard deviations
  // divided by sqrt(countScale).
  const auto addNoise = [this, n](float * buffer, std::mt19937 & random, double countScale) {
    if (!(m_NoiseLevel > 0.0 || (m_ScannerNoise && m_BackgroundNoise > 0.0)))
      return;
    std::normal_distribution<double> normal(0.0, 1.0);
    const double scale = 1.0 / std::sqrt(countScale);
    for (std::size_t i = 0; i < n; ++i)
    {
      const double v = buffer[i];
      const double z = normal(random); // drawn for every voxel: the noise field does not depend on v
      if (m_ScannerNoise)
      {
        // Noise everywhere, negative values kept, as in a reconstructed image.
        const double variance = m_NoiseLevel * m_NoiseLevel * std::max(0.0, v) * kCortexUptake +
                                m_BackgroundNoise * m_BackgroundNoise;
        buffer[i] = static_cast<float>(v + scale * std::sqrt(variance) * z);
      }
      else if (v > 0.0)
        buffer[i] = static_cast<float>(std::max(0.0, v + scale * m_NoiseLevel * std::sqrt(v * kCortexUptake) * z));
    }
  };
  const auto applyUnits = [this, n](float * buffer) {
    if (m_UnitScale != 1.0)
    {
      for (std::size_t i = 0; i < n; ++i)
        buffer[i] = static_cast<float>(buffer[i] * m_UnitScale);
    }
  };

  // Dynamic frames from the noise-free static PET and the blurred brain mask (blood).
  m_Frames.clear();
  if (!m_FrameDurations.empty())
  {
    for (double d : m_FrameDurations)
    {
      if (!(d > 0.0) || !std::isfinite(d))
      {
        itkExceptionMacro("frame durations must be finite and positive");
      }
    }
    auto brain = VolumeType::New();
    brain->CopyInformation(m_MRI);
    brain->SetRegions(region);
    brain->Allocate();
    for (itk::ImageRegionConstIteratorWithIndex<VolumeType> it(m_MRI, region); !it.IsAtEnd(); ++it)
      brain->SetPixel(it.GetIndex(), it.Get() > 0.0f ? 1.0f : 0.0f);
    // (the recursive Gaussian rings by ~1e-4 around the mask's edge: M is clamped to [0, 1])
    const VolumeType::Pointer blood = onPETGrid(blurOf(brain));
    const float * tissue = m_PET->GetBufferPointer();
    const float * vessels = blood->GetBufferPointer();
    for (std::size_t k = 0; k < m_FrameDurations.size(); ++k)
    {
      const double t = this->FrameMidTime(k);
      const double u = TissueFraction(t), b = kBloodVolume * BloodActivity(t);
      auto frame = VolumeType::New();
      frame->CopyInformation(m_PET);
      frame->SetRegions(m_PET->GetLargestPossibleRegion());
      frame->Allocate();
      float * buffer = frame->GetBufferPointer();
      for (std::size_t i = 0; i < n; ++i)
        buffer[i] = static_cast<float>(tissue[i] * u + std::clamp(static_cast<double>(vessels[i]), 0.0, 1.0) * b);
      std::seed_seq seeds{ m_Seed, static_cast<unsigned int>(k + 1) };
      std::mt19937 random(seeds);
      addNoise(buffer, random, m_FrameDurations[k] / kStaticDurationS);
      applyUnits(buffer);
      m_Frames.push_back(frame);
    }
  }

  std::mt19937 random(m_Seed);
  addNoise(m_PET->GetBufferPointer(), random, 1.0);
  applyUnits(m_PET->GetBufferPointer());
}

double
SimulatedPET::TissueFraction(double t)
{
  return (1.0 - std::exp(-t / kTrappingTimeS)) / (1.0 - std::exp(-kStaticTimeS / kTrappingTimeS));
}

double
SimulatedPET::BloodActivity(double t)
{
  return kBloodPeak * std::exp(-t / kBloodClearanceS) + kBloodTail;
}

double
SimulatedPET::FrameStart(std::size_t k) const
{
  double start = 0.0;
  for (std::size_t j = 0; j < k && j < m_FrameDurations.size(); ++j)
    start += m_FrameDurations[j];
  return start;
}

void
SimulatedPET::SetOrientation(const std::string & code)
{
  // Each letter names the LPS direction of one index axis: every world axis once.
  bool seen[3] = { false, false, false };
  for (char c : code)
  {
    const int w = (c == 'L' || c == 'R') ? 0 : (c == 'P' || c == 'A') ? 1 : (c == 'S' || c == 'I') ? 2 : -1;
    if (w < 0 || seen[w])
    {
      itkExceptionMacro("orientation '" << code << "' is not three letters naming x (L/R), y (P/A) and z (S/I) once each");
    }
    seen[w] = true;
  }
  if (code.size() != 3)
  {
    itkExceptionMacro("orientation '" << code << "' is not three letters naming x (L/R), y (P/A) and z (S/I) once each");
  }
  m_Orientation = code;
  this->Modified();
}

VolumeType::DirectionType
SimulatedPET::GridDirection() const
{
  VolumeType::DirectionType d;
  d.Fill(0.0);
  for (int a = 0; a < 3; ++a)
  {
    const char c = m_Orientation[a];
    const int w = (c == 'L' || c == 'R') ? 0 : (c == 'P' || c == 'A') ? 1 : 2;
    d(w, a) = (c == 'L' || c == 'P' || c == 'S') ? 1.0 : -1.0;
  }
  // The tilt: a rotation of the grid about its first index axis.
  const double t = m_ObliqueDegrees * kDegree;
  VolumeType::DirectionType tilt;
  tilt.SetIdentity();
  tilt(1, 1) = std::cos(t);
  tilt(1, 2) = -std::sin(t);
  tilt(2, 1) = std::sin(t);
  tilt(2, 2) = std::cos(t);
  return d * tilt;
}

void
SimulatedPET::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "FWHMMm: " << m_FWHMMm << "\n";
  os << indent << "VoxelSizeMm: " << m_VoxelSizeMm << "\n";
  os << indent << "NoiseLevel: " << m_NoiseLevel << "\n";
  os << indent << "ScannerNoise: " << m_ScannerNoise << ", BackgroundNoise: " << m_BackgroundNoise << "\n";
  os << indent << "Orientation: " << m_Orientation << ", ObliqueDegrees: " << m_ObliqueDegrees << "\n";
  os << indent << "AxialFieldOfViewMm: " << m_AxialFieldOfViewMm << ", UnitScale: " << m_UnitScale << "\n";
  os << indent << "Seed: " << m_Seed << "\n";
  os << indent << "HypometabolismFactor: " << m_HypometabolismFactor << "\n";
  os << indent << "HypometabolismSide: " << m_HypometabolismSide << "\n";
  os << indent << "Frames: " << m_FrameDurations.size() << "\n";
  os << indent << "HypometabolicSpheres: " << m_HypometabolicSpheres.size() << "\n";
}

} // namespace depvr
