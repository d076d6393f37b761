#include "depvrForegroundMask.h"

#include "depvrBackgroundEstimate.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include <algorithm>
#include <cmath>

namespace depvr {
namespace {
MaskSpatialObjectType::Pointer AsObject(MaskImageType * image)
{
  auto object = MaskSpatialObjectType::New();
  object->SetImage(image);
  object->Update();
  return object;
}

/** Fraction of image's voxel centres inside mask (every 4th voxel along each axis). */
double InsideFraction(const VolumeType * image, const MaskSpatialObjectType * mask)
{
  const auto region = image->GetLargestPossibleRegion();
  std::size_t inside = 0, all = 0;
  itk::ImageRegionConstIteratorWithIndex<VolumeType> it(image, region);
  for (it.GoToBegin(); !it.IsAtEnd(); ++it) {
    const auto & i = it.GetIndex();
    if ((i[0] - region.GetIndex(0)) % 4 || (i[1] - region.GetIndex(1)) % 4 || (i[2] - region.GetIndex(2)) % 4)
      continue;
    VolumeType::PointType x;
    image->TransformIndexToPhysicalPoint(i, x);
    ++all;
    if (mask->IsInsideInWorldSpace(x))
      ++inside;
  }
  return all ? static_cast<double>(inside) / static_cast<double>(all) : 0.0;
}
} // namespace

ForegroundMask ComputeForegroundMask(const VolumeType * image, double cellMm)
{
  ForegroundMask m;
  const BackgroundEstimate background = EstimateBackground(image);
  m.Threshold = background.Threshold;
  const auto region = image->GetLargestPossibleRegion();
  const auto size = region.GetSize();
  const auto spacing = image->GetSpacing();

  // Cells of k voxels per axis; fine voxel i belongs to cell round(i / k) (the cell whose centre,
  // a fine voxel's centre, is nearest), so the coarse grid shares the volume's origin.
  unsigned int k[3];
  MaskImageType::SizeType coarseSize;
  MaskImageType::SpacingType coarseSpacing;
  for (unsigned int a = 0; a < 3; ++a) {
    k[a] = static_cast<unsigned int>(std::max(1.0, std::round(cellMm / spacing[a])));
    coarseSize[a] = (size[a] - 1 + k[a] / 2) / k[a] + 1;
    coarseSpacing[a] = spacing[a] * k[a];
  }
  auto cells = MaskImageType::New();
  cells->SetRegions(coarseSize);
  cells->SetSpacing(coarseSpacing);
  VolumeType::PointType origin;
  image->TransformIndexToPhysicalPoint(region.GetIndex(), origin);
  cells->SetOrigin(origin);
  cells->SetDirection(image->GetDirection());
  cells->Allocate(true);

  double weight = 0.0, sum[3] = { 0.0, 0.0, 0.0 };
  itk::ImageRegionConstIteratorWithIndex<VolumeType> it(image, region);
  for (it.GoToBegin(); !it.IsAtEnd(); ++it) {
    const float v = it.Get();
    if (!(v > m.Threshold) || !std::isfinite(v))
      continue;
    const auto & i = it.GetIndex();
    MaskImageType::IndexType c;
    for (unsigned int a = 0; a < 3; ++a)
      c[a] = static_cast<long>((i[a] - region.GetIndex(a) + k[a] / 2) / k[a]);
    cells->SetPixel(c, 1);
    const double w = static_cast<double>(v) - m.Threshold;
    VolumeType::PointType x;
    image->TransformIndexToPhysicalPoint(i, x);
    for (unsigned int a = 0; a < 3; ++a)
      sum[a] += w * x[a];
    weight += w;
    ++m.ForegroundVoxels;
  }
  if (weight > 0.0) {
    for (unsigned int a = 0; a < 3; ++a)
      m.CentreOfMass[a] = sum[a] / weight;
  } else {
    VolumeType::IndexType last;
    for (unsigned int a = 0; a < 3; ++a)
      last[a] = region.GetIndex(a) + static_cast<long>(size[a]) - 1;
    VolumeType::PointType x;
    image->TransformIndexToPhysicalPoint(last, x);
    for (unsigned int a = 0; a < 3; ++a)
      m.CentreOfMass[a] = 0.5 * (origin[a] + x[a]);
  }

  // Dilation by one cell (26-neighbourhood).
  m.Image = MaskImageType::New();
  m.Image->CopyInformation(cells);
  m.Image->SetRegions(cells->GetLargestPossibleRegion());
  m.Image->Allocate(true);
  MaskImageType::IndexType c;
  for (c[2] = 0; c[2] < static_cast<long>(coarseSize[2]); ++c[2])
    for (c[1] = 0; c[1] < static_cast<long>(coarseSize[1]); ++c[1])
      for (c[0] = 0; c[0] < static_cast<long>(coarseSize[0]); ++c[0]) {
        if (!cells->GetPixel(c))
          continue;
        MaskImageType::IndexType n;
        for (n[2] = std::max(0L, c[2] - 1); n[2] <= std::min<long>(coarseSize[2] - 1, c[2] + 1); ++n[2])
          for (n[1] = std::max(0L, c[1] - 1); n[1] <= std::min<long>(coarseSize[1] - 1, c[1] + 1); ++n[1])
            for (n[0] = std::max(0L, c[0] - 1); n[0] <= std::min<long>(coarseSize[0] - 1, c[0] + 1); ++n[0])
              m.Image->SetPixel(n, 1);
      }
  m.Object = AsObject(m.Image);
  m.InsideFraction = InsideFraction(image, m.Object);
  return m;
}

ForegroundMask MaskFromVolume(const VolumeType * mask, const VolumeType * image)
{
  ForegroundMask m;
  m.Image = MaskImageType::New();
  m.Image->CopyInformation(mask);
  m.Image->SetRegions(mask->GetLargestPossibleRegion());
  m.Image->Allocate(true);
  const std::size_t n = mask->GetLargestPossibleRegion().GetNumberOfPixels();
  const float * in = mask->GetBufferPointer();
  unsigned char * out = m.Image->GetBufferPointer();
  for (std::size_t i = 0; i < n; ++i)
    out[i] = in[i] > 0.0f ? 1 : 0;
  m.Object = AsObject(m.Image);

  const BackgroundEstimate background = EstimateBackground(image);
  m.Threshold = background.Threshold;
  double weight = 0.0, sum[3] = { 0.0, 0.0, 0.0 };
  std::size_t inside = 0, all = 0;
  itk::ImageRegionConstIteratorWithIndex<VolumeType> it(image, image->GetLargestPossibleRegion());
  for (it.GoToBegin(); !it.IsAtEnd(); ++it) {
    VolumeType::PointType x;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), x);
    ++all;
    if (!m.Object->IsInsideInWorldSpace(x))
      continue;
    ++inside;
    const float v = it.Get();
    if (!(v > m.Threshold) || !std::isfinite(v))
      continue;
    ++m.ForegroundVoxels;
    const double w = static_cast<double>(v) - m.Threshold;
    for (unsigned int a = 0; a < 3; ++a)
      sum[a] += w * x[a];
    weight += w;
  }
  m.InsideFraction = all ? static_cast<double>(inside) / static_cast<double>(all) : 0.0;
  if (weight > 0.0)
    for (unsigned int a = 0; a < 3; ++a)
      m.CentreOfMass[a] = sum[a] / weight;
  else
    m.CentreOfMass = ComputeForegroundMask(image).CentreOfMass;
  return m;
}

} // namespace depvr
