#include "depvrOutlierMask.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkLinearInterpolateImageFunction.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace depvr {
namespace {
VolumeType::Pointer Blank(const VolumeType * like)
{
  auto image = VolumeType::New();
  image->CopyInformation(like);
  image->SetRegions(like->GetLargestPossibleRegion());
  image->Allocate(true);
  return image;
}

VolumeType::Pointer Smooth(const VolumeType * image, double sigmaMm)
{
  auto blur = itk::SmoothingRecursiveGaussianImageFilter<VolumeType, VolumeType>::New();
  blur->SetInput(image);
  blur->SetSigma(sigmaMm);
  blur->Update();
  VolumeType::Pointer out = blur->GetOutput();
  out->DisconnectPipeline();
  return out;
}
} // namespace

namespace
{
constexpr itk::SizeValueType kLeastAnalysisVoxels = 4; // along each axis: the recursive Gaussian's least
} // namespace

OutlierMask ComputeOutlierMask(const VolumeType * fixed, const VolumeType * moving, const ForegroundMask & mask,
                               const itk::Transform<double, 3, 3> * transform, unsigned int bins, double fraction,
                               double sigmaMm)
{
  OutlierMask result;
  // The analysis grid: the fixed grid, every stride-th voxel along each axis so that its voxels
  // are about 2 mm (the smoothing's sigma is several mm; a finer grid only costs time). The stride
  // is per axis: with one stride from the finest spacing, 0.5 x 0.5 x 3 mm voxels in 12 slices
  // left 3 analysis slices (ITK's recursive Gaussian needs 4) and 24 mm between them.
  const auto fixedRegion = fixed->GetLargestPossibleRegion();
  std::array<long, 3> stride;
  for (unsigned int a = 0; a < 3; ++a)
    stride[a] = std::max(1L, static_cast<long>(std::floor(2.0 / fixed->GetSpacing()[a])));
  auto grid = VolumeType::New();
  {
    VolumeType::RegionType region;
    VolumeType::SpacingType spacing;
    for (unsigned int a = 0; a < 3; ++a)
    {
      region.SetSize(a, (fixedRegion.GetSize(a) + stride[a] - 1) / stride[a]);
      spacing[a] = fixed->GetSpacing()[a] * static_cast<double>(stride[a]);
      if (region.GetSize(a) < kLeastAnalysisVoxels)
        return result; // too thin to smooth: nothing evaluated, nothing excluded
    }
    VolumeType::PointType origin;
    fixed->TransformIndexToPhysicalPoint(fixedRegion.GetIndex(), origin);
    grid->SetRegions(region);
    grid->SetSpacing(spacing);
    grid->SetOrigin(origin);
    grid->SetDirection(fixed->GetDirection());
  }
  const auto region = grid->GetLargestPossibleRegion();
  auto interpolator = itk::LinearInterpolateImageFunction<VolumeType, double>::New();
  interpolator->SetInputImage(moving);

  // The pairs (fixed, moving) of the grid's voxels in the mask that map inside the moving volume.
  std::vector<std::size_t> where;
  std::vector<float> f, m;
  itk::ImageRegionConstIteratorWithIndex<VolumeType> it(grid, region);
  for (std::size_t k = 0; !it.IsAtEnd(); ++it, ++k) {
    VolumeType::IndexType i;
    for (unsigned int a = 0; a < 3; ++a)
      i[a] = fixedRegion.GetIndex(a) + stride[a] * it.GetIndex()[a];
    VolumeType::PointType x;
    fixed->TransformIndexToPhysicalPoint(i, x);
    if (!mask.Object->IsInsideInWorldSpace(x))
      continue;
    const auto y = transform->TransformPoint(x);
    if (!interpolator->IsInsideBuffer(y))
      continue;
    where.push_back(k);
    f.push_back(fixed->GetPixel(i));
    m.push_back(static_cast<float>(interpolator->Evaluate(y)));
  }
  result.Voxels = where.size();
  if (where.empty() || !(fraction > 0.0) || bins < 2)
    return result;

  const auto range = [](const std::vector<float> & v) {
    const auto mm = std::minmax_element(v.begin(), v.end());
    return std::make_pair(static_cast<double>(*mm.first), std::max(1e-12, static_cast<double>(*mm.second - *mm.first)));
  };
  const auto rf = range(f), rm = range(m);
  std::vector<unsigned int> bf(where.size()), bm(where.size());
  std::vector<double> joint(static_cast<std::size_t>(bins) * bins, 0.0), pf(bins, 0.0), pm(bins, 0.0);
  for (std::size_t i = 0; i < where.size(); ++i) {
    bf[i] = std::min(bins - 1, static_cast<unsigned int>((f[i] - rf.first) / rf.second * bins));
    bm[i] = std::min(bins - 1, static_cast<unsigned int>((m[i] - rm.first) / rm.second * bins));
    joint[bf[i] * bins + bm[i]] += 1.0;
    pf[bf[i]] += 1.0;
    pm[bm[i]] += 1.0;
  }
  const double total = static_cast<double>(where.size());

  // PMI on the fixed grid (0 outside), and the weight (1 where evaluated) for the normalised smoothing.
  VolumeType::Pointer pmi = Blank(grid), weight = Blank(grid);
  float * p = pmi->GetBufferPointer();
  float * w = weight->GetBufferPointer();
  double sum = 0.0;
  for (std::size_t i = 0; i < where.size(); ++i) {
    const double v = std::log(joint[bf[i] * bins + bm[i]] * total / (pf[bf[i]] * pm[bm[i]]));
    p[where[i]] = static_cast<float>(v);
    w[where[i]] = 1.0f;
    sum += v;
  }
  result.MeanPMI = sum / total;
  const VolumeType::Pointer sp = Smooth(pmi, sigmaMm), sw = Smooth(weight, sigmaMm);
  const float * a = sp->GetBufferPointer();
  const float * b = sw->GetBufferPointer();
  std::vector<float> smoothed(where.size());
  for (std::size_t i = 0; i < where.size(); ++i)
    smoothed[i] = b[where[i]] > 1e-6f ? a[where[i]] / b[where[i]] : std::numeric_limits<float>::lowest();
  std::vector<float> sorted = smoothed;
  const std::size_t cut = std::min(sorted.size() - 1, static_cast<std::size_t>(fraction * static_cast<double>(sorted.size())));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(cut), sorted.end());
  const float threshold = sorted[cut];

  // The kept mask, on the analysis grid: evaluated voxels whose smoothed PMI is at or above the threshold.
  auto keep = MaskImageType::New();
  keep->CopyInformation(grid);
  keep->SetRegions(region);
  keep->Allocate(true);
  unsigned char * out = keep->GetBufferPointer();
  double excludedSum = 0.0;
  for (std::size_t i = 0; i < where.size(); ++i) {
    if (smoothed[i] >= threshold)
      out[where[i]] = 1;
    else {
      ++result.Excluded;
      excludedSum += p[where[i]];
    }
  }
  result.MeanExcludedPMI = result.Excluded ? excludedSum / static_cast<double>(result.Excluded) : 0.0;
  result.Mask = mask;
  result.Mask.Image = keep;
  result.Mask.Object = MaskSpatialObjectType::New();
  result.Mask.Object->SetImage(keep);
  result.Mask.Object->Update();
  // The share of the fixed voxels inside: the mask's, less the excluded part (the analysis grid's
  // voxels stand for stride^3 fixed voxels each).
  result.Mask.InsideFraction = std::max(0.0, mask.InsideFraction * (1.0 - static_cast<double>(result.Excluded) /
                                                                         static_cast<double>(result.Voxels)));
  result.Mask.ForegroundVoxels = 0; // not counted again
  return result;
}

} // namespace depvr
