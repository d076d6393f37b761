#include "depvrVolumeStatistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace depvr
{
namespace
{
constexpr unsigned kSubsampleBits = 18;        // percentiles from at most 2^18 voxels
constexpr double kFlatGradientFraction = 1e-6; // of the value range per finest spacing
} // namespace

void
FiniteRange(const VolumeType * image, double & minimum, double & maximum)
{
  const float * d = image->GetBufferPointer();
  const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  float lo = std::numeric_limits<float>::infinity();
  float hi = -lo;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (std::isfinite(d[i]))
    {
      lo = std::min(lo, d[i]);
      hi = std::max(hi, d[i]);
    }
  }
  if (lo > hi)
  {
    minimum = maximum = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  minimum = lo;
  maximum = hi;
}

std::vector<double>
NonZeroPercentiles(const VolumeType * image, const std::vector<double> & q)
{
  const float * d = image->GetBufferPointer();
  const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  const std::size_t stride = std::max<std::size_t>(1, n >> kSubsampleBits);
  std::vector<float> values;
  std::vector<float> all;
  for (std::size_t i = 0; i < n; i += stride)
  {
    if (std::isfinite(d[i]))
    {
      all.push_back(d[i]);
      if (d[i] != 0.0f)
      {
        values.push_back(d[i]);
      }
    }
  }
  if (values.empty() && stride > 1)
  {
    // The subsample met no non-zero voxel, but a small object (a mask of a few voxels) can lie
    // between its samples: every voxel is looked at before the volume is called empty. The
    // non-zero ones are counted first and then subsampled like the voxels, so no copy of the
    // volume is made whatever it holds.
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      count += d[i] != 0.0f && std::isfinite(d[i]);
    }
    const std::size_t every = std::max<std::size_t>(1, count >> kSubsampleBits);
    std::size_t seen = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (d[i] != 0.0f && std::isfinite(d[i]) && seen++ % every == 0)
      {
        values.push_back(d[i]);
      }
    }
  }
  if (values.empty())
  {
    values.swap(all);
  }
  std::vector<double> out;
  if (values.empty())
  {
    out.assign(q.size(), 0.0);
    return out;
  }
  // Selection instead of a full sort: each percentile needs two order statistics.
  auto order = [&values](std::size_t i) {
    std::nth_element(values.begin(), values.begin() + static_cast<long>(i), values.end());
    return values[i];
  };
  for (double p : q)
  {
    const double position = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size() - 1);
    const std::size_t i = static_cast<std::size_t>(position);
    const std::size_t j = std::min(i + 1, values.size() - 1);
    const double f = position - static_cast<double>(i);
    const double vi = order(i);
    const double vj = j == i ? vi : order(j);
    out.push_back(vi + f * (vj - vi));
  }
  return out;
}

double
FlatGradientThreshold(const VolumeType * image)
{
  const auto p = NonZeroPercentiles(image, { 1.0, 99.0 });
  double range = p[1] - p[0];
  if (!(range > 0.0))
  {
    double minimum, maximum;
    FiniteRange(image, minimum, maximum);
    range = maximum - minimum; // NaN without finite voxels
  }
  const auto spacing = image->GetSpacing();
  const double finest = std::min(spacing[0], std::min(spacing[1], spacing[2]));
  return range > 0.0 && finest > 0.0 ? kFlatGradientFraction * range / finest : 0.0;
}

std::array<double, 2>
DefaultRampRange(const VolumeType * image, double low, double high, double width)
{
  if (high > low)
  {
    return { { low, high } };
  }
  if (low == 0.0)
  {
    return { { 0.0, width } };
  }
  double minimum, maximum;
  FiniteRange(image, minimum, maximum);
  if (low > 0.0 && minimum < low)
  {
    // A mask with a stray negative voxel still ramps from its zero background.
    return { { std::max(minimum, 0.0), low } };
  }
  if (minimum < low)
  {
    return { { minimum, low } };
  }
  return { { low - width, low } };
}

} // namespace depvr
