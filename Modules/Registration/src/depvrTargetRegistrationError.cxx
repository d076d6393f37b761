#include "depvrTargetRegistrationError.h"

#include <algorithm>

namespace depvr
{
TargetRegistrationError
ComputeTargetRegistrationError(const itk::Transform<double, 3, 3> * estimated, const itk::Transform<double, 3, 3> * truth,
                               const VolumeType * mask, unsigned int stride)
{
  TargetRegistrationError e;
  stride = std::max(1u, stride);
  const auto region = mask->GetLargestPossibleRegion();
  const auto size = region.GetSize();
  double sum = 0.0;
  VolumeType::IndexType index;
  for (index[2] = region.GetIndex(2); index[2] < region.GetIndex(2) + static_cast<long>(size[2]); index[2] += stride)
    for (index[1] = region.GetIndex(1); index[1] < region.GetIndex(1) + static_cast<long>(size[1]); index[1] += stride)
      for (index[0] = region.GetIndex(0); index[0] < region.GetIndex(0) + static_cast<long>(size[0]);
           index[0] += stride)
      {
        if (!(mask->GetPixel(index) > 0.0f))
          continue;
        VolumeType::PointType x;
        mask->TransformIndexToPhysicalPoint(index, x);
        const double d = estimated->TransformPoint(x).EuclideanDistanceTo(truth->TransformPoint(x));
        sum += d;
        e.Maximum = std::max(e.Maximum, d);
        ++e.Points;
      }
  e.Mean = e.Points ? sum / static_cast<double>(e.Points) : 0.0;
  return e;
}

} // namespace depvr
