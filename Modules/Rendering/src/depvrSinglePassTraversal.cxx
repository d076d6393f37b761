// The single pass: both volumes on one traversal of each ray (thesis 5.1.1.2), on their own
// grids or on one voxel grid, sample by sample.
#include "depvrRayTraversals.h"

namespace depvr
{
namespace detail
{
namespace
{
/** Composites sample k in each volume that samples it there, the reference first (its cell
 * refCell, the dependent's depCell); returns true when the reference ray has become opaque. The
 * sample tail of TraceBoth and TraceBothSameGridLoop. */
template <bool Color, bool Shade>
DEPVR_INLINE bool
CompositeBoth(const RenderContext & c, const PixelRay & r, long k, bool refSampled, const Cell & refCell,
              bool depSampled, const Cell & depCell, Accumulator & ref, Accumulator & dep, CellGradients & gradients,
              uint64_t & refSamples, uint64_t & depSamples, bool & dependentDone)
{
  if (refSampled)
  {
    ++refSamples;
    if (ReferenceSample<Color, Shade>(c, r, k, refCell, ref, gradients))
    {
      return true;
    }
  }
  if (depSampled)
  {
    ++depSamples;
    dependentDone = DependentSample(c, r, k, depCell, dep);
  }
  return false;
}

/** Both volumes on one traversal (thesis 5.1.1.2): returns the termination sample, or -1.
 * Each volume remembers until which sample it stays in an empty block (the ray is straight and
 * blocks are convex), so neither is located there again; the ray leaps where both are empty. */
template <bool Color, bool Shade>
inline long
TraceBoth(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep, uint64_t & refSamples,
          uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * depGrid = c.DependentGrid;
  bool dependentDone = false;
  long refEmptyUntil = 0; // samples before this index are in an empty reference block
  long depEmptyUntil = 0;
  Cell refCell = CellOf(c.Reference), depCell = CellOf(c.Dependent);
  CellGradients gradients(c.Reference);
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      const bool dependentActive = !dependentDone && k >= r.DependentFirst && k <= r.DependentLast;
      bool refEmpty = k < refEmptyUntil;
      bool refLocated = false;
      if (!refEmpty)
      {
        LocateSample(c.Reference, r.ReferenceSamples, k, refCell);
        refLocated = true;
        if (refGrid && refGrid->IsEmpty(refCell))
        {
          refEmpty = true;
          refEmptyUntil = NextSampleAfterBlock(*refGrid, r.Reference, refCell, s.T0, s.InvStep, k);
        }
      }
      bool depEmpty = !dependentActive || k < depEmptyUntil;
      if (!depEmpty)
      {
        if (c.SameGrid && refLocated)
        {
          depCell = refCell; // the same arithmetic on the same numbers: the same cell
        }
        else
        {
          LocateSample(c.Dependent, r.DependentSamples, k, depCell);
        }
        if (depGrid && depGrid->IsEmpty(depCell))
        {
          depEmpty = true;
          depEmptyUntil = NextSampleAfterBlock(*depGrid, r.Dependent, depCell, s.T0, s.InvStep, k);
        }
      }
      if (refEmpty && depEmpty)
      {
        // Leap to where either volume may have something again.
        long next = refEmptyUntil;
        if (dependentActive)
        {
          next = std::min(next, depEmptyUntil);
        }
        else if (!dependentDone && k < r.DependentFirst)
        {
          next = std::min(next, r.DependentFirst);
        }
        k = std::max(next, k + 1);
        continue;
      }
      if (CompositeBoth<Color, Shade>(c, r, k, !refEmpty && (!refGrid || refGrid->IsCellVisible(refCell)), refCell,
                                      !depEmpty && (!depGrid || depGrid->IsCellVisible(depCell)), depCell, ref, dep,
                                      gradients, refSamples, depSamples, dependentDone))
      {
        return k;
      }
      ++k;
    }
  }
  return -1;
}

/** TraceBoth for a dependent on the reference's voxel grid (PairGrid set, and so both volumes'
 * grids, all with one block layout): one cell per sample
 * serves both volumes, and while the dependent is active the ray leaps only where both are
 * empty, over the pair's grid; inside it each volume's own block flags say which one samples.
 * Half the leaps of TraceBoth and the same picture bit for bit: a sample in an empty block of a
 * volume has opacity 0 there, whichever way it is skipped. This is the loop, on the caller's
 * locals (TraceBothSameGrid). */
template <bool Color, bool Shade>
DEPVR_INLINE long
TraceBothSameGridLoop(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep,
                      uint64_t & refSamples, uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * depGrid = c.DependentGrid;
  const EmptySpaceGrid * pairGrid = c.PairGrid;
  bool dependentDone = false;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      const bool dependentActive = !dependentDone && k >= r.DependentFirst && k <= r.DependentLast;
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      const std::size_t block = pairGrid->BlockOf(cell); // the same block in all three grids
      const EmptySpaceGrid * leap = dependentActive ? pairGrid : refGrid;
      if (leap->IsEmptyAt(block))
      {
        long next = NextSampleAfterBlock(*leap, r.Reference, cell, s.T0, s.InvStep, k);
        if (!dependentDone && k < r.DependentFirst)
        {
          next = std::min(next, r.DependentFirst);
        }
        k = std::max(next, k + 1);
        continue;
      }
      if (CompositeBoth<Color, Shade>(c, r, k, !refGrid->IsEmptyAt(block) && refGrid->IsCellVisible(cell), cell,
                                      dependentActive && !depGrid->IsEmptyAt(block) && depGrid->IsCellVisible(cell),
                                      cell, ref, dep, gradients, refSamples, depSamples, dependentDone))
      {
        return k;
      }
      ++k;
    }
  }
  return -1;
}

template <bool Color, bool Shade>
inline long
TraceBothSameGrid(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                  uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  // Locals, written back once: through the references every sample stored them to memory.
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothSameGridLoop<Color, Shade>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}
} // namespace

long
TraceBothRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
             Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples)
{
  return shade ? TraceBoth<true, true>(c, r, ref, dep, refSamples, depSamples)
               : (color ? TraceBoth<true, false>(c, r, ref, dep, refSamples, depSamples)
                        : TraceBoth<false, false>(c, r, ref, dep, refSamples, depSamples));
}

long
TraceBothSameGridRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
                     Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples)
{
  return shade ? TraceBothSameGrid<true, true>(c, r, ref, dep, refSamples, depSamples)
               : (color ? TraceBothSameGrid<true, false>(c, r, ref, dep, refSamples, depSamples)
                        : TraceBothSameGrid<false, false>(c, r, ref, dep, refSamples, depSamples));
}

} // namespace detail
} // namespace depvr
