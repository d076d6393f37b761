// The two-pass traversal: a reference pass that records each pixel's termination (and the
// surface, for the search depth), then a dependent pass over the samples in front of it.
#include "depvrRayTraversals.h"

namespace depvr
{
namespace detail
{
namespace
{
/** Reference ray: returns the termination sample, or -1. Leaps over empty blocks when the
 * context has a grid: skipped samples have opacity 0, so the result is the same bit for bit. */
template <bool Color, bool Shade>
inline long
TraceReference(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], r.ReferenceExit);
    for (long k = std::max(r.SegmentFirst[g], r.ReferenceEntry); k <= end;)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      if (grid && grid->IsEmpty(cell))
      {
        k = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, k);
        continue;
      }
      if (!grid || grid->IsCellVisible(cell))
      {
        ++samples;
        if (ReferenceSample<Color, Shade>(c, r, k, cell, acc, gradients))
        {
          return k;
        }
      }
      ++k;
    }
  }
  return -1;
}

/** Dependent ray over samples [first, last]; returns true when it has become opaque. */
inline bool
TraceDependent(const RenderContext & c, const PixelRay & r, long first, long last, Accumulator & acc,
               uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.DependentGrid;
  Cell cell = CellOf(c.Dependent);
  const long end = std::min(last, r.DependentExit);
  for (long k = std::max(first, r.DependentEntry); k <= end;)
  {
    LocateSample(c.Dependent, r.DependentSamples, k, cell);
    if (grid && grid->IsEmpty(cell))
    {
      k = NextSampleAfterBlock(*grid, r.Dependent, cell, s.T0, s.InvStep, k);
      continue;
    }
    if (!grid || grid->IsCellVisible(cell))
    {
      ++samples;
      if (DependentSample(c, r, k, cell, acc))
      {
        return true;
      }
    }
    ++k;
  }
  return false;
}
} // namespace

long
TraceReferenceRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & acc,
                  uint64_t & samples)
{
  return shade ? TraceReference<true, true>(c, r, acc, samples)
               : (color ? TraceReference<true, false>(c, r, acc, samples) : TraceReference<false, false>(c, r, acc, samples));
}

/** Dependent ray over the samples of [first, last] that cutting keeps. */
void
TraceDependentSegments(const RenderContext & c, const PixelRay & r, long first, long last, Accumulator & acc,
                       uint64_t & samples)
{
  for (int g = 0; g < r.Segments; ++g)
  {
    const long a = std::max(first, r.SegmentFirst[g]);
    const long b = std::min(last, r.SegmentLast[g]);
    if (a <= b && TraceDependent(c, r, a, b, acc, samples))
    {
      return;
    }
  }
}

/** The first kept sample with reference opacity > 0 (the reference surface), or -1. */
long
FindSurface(const RenderContext & c, const PixelRay & r, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  Cell cell = CellOf(c.Reference);
  for (int g = 0; g < r.Segments; ++g)
  {
    for (long k = r.SegmentFirst[g]; k <= r.SegmentLast[g]; ++k)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      ++samples;
      unsigned int ti;
      float tf;
      const float value = Trilinear(c.Reference.Data, cell);
      if (SampleAlpha(*c.ReferenceTable, value, k != 0 && k != s.Last, s.Weight(k), ti, tf) > 0.0f)
      {
        return k;
      }
    }
  }
  return -1;
}

/** Number of samples from the surface on that the search depth admits: (k - k_s) * step < depth. */
long
SearchDepthSamples(double depth, double step)
{
  if (!(depth < HUGE_VAL))
  {
    return std::numeric_limits<long>::max() / 4;
  }
  const double n = std::ceil(depth / step - 1e-9);
  return n <= 0.0 ? 0 : static_cast<long>(std::min(n, 1e15));
}

/** The dependent samples a pixel's dependent image composites: the dependent domain, in front of
 * the termination in limited modes, within the search depth below the surface. */
void
VisibleDependentRange(const PixelRay & r, bool limited, long term, bool searchDepth, long surface,
                      long searchSamples, long & first, long & last)
{
  first = r.DependentFirst;
  last = r.DependentLast;
  if (limited && term >= 0)
  {
    last = std::min(last, term - 1);
  }
  if (searchDepth)
  {
    if (surface < 0)
    {
      last = first - 1;
      return;
    }
    first = std::max(first, surface);
    last = std::min(last, surface + searchSamples - 1);
  }
}

} // namespace detail
} // namespace depvr
