// The comparison compositings of the dependent image (docs/exploring.md): data intermixing,
// and the statistics behind MIP, average and pick.
#include "depvrRayTraversals.h"

namespace depvr
{
namespace detail
{
DependentStatistics
GatherDependent(const RenderContext & c, const PixelRay & r, long first, long last, uint64_t & samples)
{
  DependentStatistics st;
  Cell cell = CellOf(c.Dependent);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long a = std::max(first, r.SegmentFirst[g]);
    const long b = std::min(last, r.SegmentLast[g]);
    for (long k = a; k <= b; ++k)
    {
      LocateSample(c.Dependent, r.DependentSamples, k, cell);
      ++samples;
      const float value = Trilinear(c.Dependent.Data, cell);
      if (std::isfinite(value))
      {
        ++st.Count;
        st.Maximum = std::max(st.Maximum, static_cast<double>(value));
        st.Sum += value;
      }
    }
  }
  return st;
}

/** Data intermixing (Manssour et al. 2002): the reference ray's opacities with the dependent's
 * unshaded colour at each sample (its colour at the lowest value outside its domain or where it is
 * not finite); ends at the reference termination, which it returns (or -1). */
long
TraceIntermix(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  Cell cell = CellOf(c.Reference), depCell = CellOf(c.Dependent);
  for (int g = 0; g < r.Segments; ++g)
  {
    for (long k = r.SegmentFirst[g]; k <= r.SegmentLast[g];)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      if (grid && grid->IsEmpty(cell))
      {
        k = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, k);
        continue;
      }
      if (grid && !grid->IsCellVisible(cell))
      {
        ++k;
        continue;
      }
      ++samples;
      unsigned int ti;
      float tf;
      const float value = Trilinear(c.Reference.Data, cell);
      const float alpha = SampleAlpha(*c.ReferenceTable, value, k != 0 && k != s.Last, s.Weight(k), ti, tf);
      if (alpha > 0.0f)
      {
        float position = 0.0f;
        if (k >= r.DependentFirst && k <= r.DependentLast)
        {
          LocateSample(c.Dependent, r.DependentSamples, k, depCell);
          const float v = Trilinear(c.Dependent.Data, depCell);
          position = std::isfinite(v) ? c.DependentTable->Position(v) : 0.0f;
        }
        float e[4];
        c.DependentTable->UnshadedAt(position, e);
        acc.Add(alpha, e[1], e[2], e[3]);
        if (acc.A >= c.Threshold)
        {
          return k;
        }
      }
      ++k;
    }
  }
  return -1;
}

} // namespace detail
} // namespace depvr
