#include "depvrBackgroundEstimate.h"

#include "depvrVolumeStatistics.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
constexpr unsigned kSubsampleBits = 18; // as NonZeroPercentiles: at most 2^18 voxels
constexpr int kHistogramBins = 64;      // over the lower half of the values
constexpr int kRefinements = 4;         // of the level by the median within one noise of it
constexpr double kMadToSigma = 1.4826;  // median absolute deviation -> standard deviation (Gaussian)
constexpr double kBackgroundTopFraction = 0.25; // a background's level lies in the bottom quarter of P1..P99
constexpr double kSignificantNoiseFraction = 1e-3; // of P1..P99: smaller spreads are rounding
constexpr double kSmallObjectBackgroundFraction = 0.9; // within 3 noise of the level: a small object

/** The finite voxels of a deterministic subsample, sorted. */
std::vector<float>
SortedSample(const VolumeType * image)
{
  const float * d = image->GetBufferPointer();
  const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  const std::size_t stride = std::max<std::size_t>(1, n >> kSubsampleBits);
  std::vector<float> values;
  for (std::size_t i = 0; i < n; i += stride)
  {
    if (std::isfinite(d[i]))
    {
      values.push_back(d[i]);
    }
  }
  std::sort(values.begin(), values.end());
  return values;
}

/** 1.4826 times the median distance below `level` of the sorted values below it (0 if none). */
double
LowerSpread(const std::vector<float> & sorted, double level)
{
  const auto below = std::lower_bound(sorted.begin(), sorted.end(), static_cast<float>(level));
  const std::size_t count = static_cast<std::size_t>(below - sorted.begin());
  if (count == 0)
  {
    return 0.0;
  }
  // The distances level - v fall as v rises: their median is the middle one of those voxels.
  return kMadToSigma * (level - static_cast<double>(sorted[(count - 1) / 2]));
}

/** Percentile q in [0,100] of sorted values, linear between order statistics. */
double
SortedPercentile(const std::vector<float> & sorted, double q)
{
  const double position = std::clamp(q, 0.0, 100.0) / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(position);
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (position - static_cast<double>(i)) * (static_cast<double>(sorted[j]) - sorted[i]);
}
} // namespace

BackgroundEstimate
EstimateBackground(const VolumeType * image)
{
  BackgroundEstimate b;
  const std::vector<float> v = SortedSample(image);
  if (v.empty())
  {
    return b;
  }
  const double low = v.front();
  const double median = SortedPercentile(v, 50.0);
  if (!(median > low))
  {
    // Half the voxels share the lowest value: an exact background.
    b.Level = low;
    b.Threshold = low;
    b.Fraction = static_cast<double>(std::upper_bound(v.begin(), v.end(), v.front()) - v.begin()) /
                 static_cast<double>(v.size());
    return b;
  }
  // The mode of the lower half: the fullest bin of a coarse histogram, then the median of the
  // voxels within one noise of it, a few times (a histogram's fullest bin alone wanders over the
  // flat top of the peak).
  std::vector<std::size_t> counts(kHistogramBins, 0);
  const double width = (median - low) / kHistogramBins;
  const auto halfEnd = std::upper_bound(v.begin(), v.end(), static_cast<float>(median));
  for (auto it = v.begin(); it != halfEnd; ++it)
  {
    const int bin = std::min(kHistogramBins - 1, static_cast<int>((*it - low) / width));
    ++counts[static_cast<std::size_t>(bin)];
  }
  const int mode = static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  b.Level = low + (mode + 0.5) * width;
  for (int iteration = 0; iteration <= kRefinements; ++iteration)
  {
    b.Noise = LowerSpread(v, b.Level);
    if (iteration == kRefinements || !(b.Noise > 0.0))
      break;
    const auto first = std::lower_bound(v.begin(), v.end(), static_cast<float>(b.Level - b.Noise));
    const auto last = std::upper_bound(v.begin(), v.end(), static_cast<float>(b.Level + b.Noise));
    if (last - first < 2)
      break;
    b.Level = *(first + (last - first) / 2);
  }
  b.Threshold = b.Level + kBackgroundNoiseMultiple * b.Noise;
  const auto near0 = std::lower_bound(v.begin(), v.end(), static_cast<float>(b.Level - 3.0 * b.Noise));
  const auto near1 = std::upper_bound(v.begin(), v.end(), static_cast<float>(b.Level + 3.0 * b.Noise));
  b.Fraction = static_cast<double>(near1 - near0) / static_cast<double>(v.size());
  // A background lies at the low end of the values (the bottom quarter of P1..P99): a tissue
  // that happens to be the lower half's mode is not one. An object in under 1% of the voxels (a
  // small animal, a phantom in a wide field of view) leaves P1..P99 all background, its level in
  // the middle: when the peak holds nearly all voxels (no tissue does), P99.99 is the top instead.
  const double p1 = SortedPercentile(v, 1.0), p99 = SortedPercentile(v, 99.0);
  const double top = b.Fraction >= kSmallObjectBackgroundFraction ? std::max(p99, SortedPercentile(v, 99.99)) : p99;
  const bool atLowEnd = b.Level <= p1 + kBackgroundTopFraction * (top - p1);
  // Noise below a thousandth of the value range is rounding (a blurred image's tails), not noise.
  const bool significant = b.Noise > kSignificantNoiseFraction * (p99 - p1);
  // Noise takes many values: where most voxels near the level hold exactly the level, the volume
  // is piecewise constant (a mask, a label map, a phantom) and the spread is between its values.
  const auto same = std::equal_range(v.begin(), v.end(), static_cast<float>(b.Level));
  const auto w0 = std::lower_bound(v.begin(), v.end(), static_cast<float>(b.Level - b.Noise));
  const auto w1 = std::upper_bound(v.begin(), v.end(), static_cast<float>(b.Level + b.Noise));
  const bool continuous = 2 * (same.second - same.first) < (w1 - w0);
  b.Noisy = significant && continuous && atLowEnd && b.Fraction >= BackgroundEstimate::kMinimumBackgroundFraction;
  if (!b.Noisy)
  {
    b.Threshold = b.Level;
  }
  return b;
}

std::vector<double>
ForegroundPercentiles(const VolumeType * image, const BackgroundEstimate & background, const std::vector<double> & q)
{
  if (!background.Noisy)
  {
    return NonZeroPercentiles(image, q);
  }
  std::vector<float> v = SortedSample(image);
  v.erase(v.begin(), std::upper_bound(v.begin(), v.end(), static_cast<float>(background.Threshold)));
  std::vector<double> out;
  for (double p : q)
  {
    out.push_back(v.empty() ? background.Threshold : SortedPercentile(v, p));
  }
  return out;
}

} // namespace depvr
