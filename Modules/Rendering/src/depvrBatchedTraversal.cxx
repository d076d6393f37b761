// The batched traversals: four samples of a ray at a time where the CPU has AVX2 (chosen at run
// time), the pair on one voxel grid and the reference alone, with the pictures of the
// sample-by-sample loops bit for bit.
#include "depvrRayTraversals.h"

namespace depvr
{
namespace detail
{
namespace
{
/** The lanes of a batch before the first (of n) whose block `leapEmpty` flags: the ray leaps
 * from there. laneFlags(l, block, base) is called for each lane before it, in order. */
template <class LaneFlags>
DEPVR_INLINE long
ScanLanes(const CellBatch & b, long n, const uint8_t * leapEmpty, const LaneFlags & laneFlags)
{
  for (long l = 0; l < n; ++l)
  {
    const std::size_t block = static_cast<std::size_t>(b.Block[l]);
    if (leapEmpty[block])
    {
      return l;
    }
    laneFlags(l, block, static_cast<unsigned long>(b.Base[l]));
  }
  return n;
}

/** ReferenceSampleOf for lane `lane` (sample k) of a batch: its value from the batch when the
 * batch interpolated the reference four wide, and its table entry too when `tabled` (the batch's
 * TableIndex[0]), else from its cell; the cell (in `cell`) is built only when the scalar
 * interpolation or shading asks for it. */
template <bool Color, bool Shade>
DEPVR_INLINE bool
BatchedReferenceSample(const RenderContext & c, const PixelRay & r, long k, const CellBatch & b, int lane, bool wide,
                       bool tabled, Cell & cell, Accumulator & acc, CellGradients & gradients)
{
  bool located = !wide;
  if (located)
  {
    b.CellAt(lane, cell);
  }
  auto getCell = [&]() -> const Cell & {
    if (!located)
    {
      b.CellAt(lane, cell);
      located = true;
    }
    return cell;
  };
  if (tabled)
  {
    if (!((b.Finite[0] >> lane) & 1u))
    {
      return false; // SampleAlpha's opacity 0
    }
    const unsigned int ti = static_cast<unsigned int>(b.TableIndex[0][lane]);
    const float tf = b.TableFraction[0][lane];
    const bool interior = k != 0 && k != r.Samples.Last;
    const float alpha = SampleAlphaAtIndex(*c.ReferenceTable, ti, tf, interior, r.Samples.Weight(k));
    return ReferenceSampleAt<Color, Shade>(c, getCell, alpha, ti, tf, acc, gradients);
  }
  const float value = wide ? b.Value[0][lane] : Trilinear(c.Reference.Data, cell);
  return ReferenceSampleOf<Color, Shade>(c, r, k, getCell, value, acc, gradients);
}

/** The loop of TraceReferenceBatched, on its caller's locals. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) DEPVR_INLINE long
TraceReferenceBatchedLoop(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  const unsigned long * blocks = grid->GetBlocksPerAxis();
  const uint8_t * empty = grid->GetEmptyFlags();
  const uint64_t * cells = grid->GetCellFlags();
  const BatchGrid batchGrid(c.Reference, blocks);
  const ClassificationTable & refTable = *c.ReferenceTable;
  const bool refPositions = refTable.HasFloatPositions();
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  CellBatch b;
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], r.ReferenceExit);
    for (long k = std::max(r.SegmentFirst[g], r.ReferenceEntry); k <= end;)
    {
      LocateBatch(batchGrid, r.ReferenceSamples.Origin, r.ReferenceSamples.Delta, k, b);
      const long n = std::min(4L, end - k + 1);
      unsigned int sampled = 0;
      const long lanes = ScanLanes(b, n, empty, [&](long l, std::size_t, unsigned long base) {
        sampled |= (EmptySpaceGrid::IsCellBitSet(cells, base) ? 1u : 0u) << l;
      });
      const bool wide = (sampled & (sampled - 1)) != 0;
      if (wide)
      {
        TrilinearBatch(c.Reference.Data, c.Reference.Next, b, 0);
        if (refPositions)
        {
          refTable.PositionsOf(b.Value[0], b.TableIndex[0], b.TableFraction[0], b.Finite[0]);
        }
      }
      for (unsigned int todo = sampled; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        const long kl = k + lane;
        ++samples;
        if (BatchedReferenceSample<Color, Shade>(c, r, kl, b, lane, wide, wide && refPositions, cell, acc,
                                                 gradients))
        {
          return kl;
        }
      }
      long next = k + lanes;
      if (lanes < n)
      {
        const long kl = k + lanes;
        b.CellAt(static_cast<int>(lanes), cell);
        next = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, kl);
      }
      k = next;
    }
  }
  return -1;
}

/** TraceReference four samples at a time (AVX2), as TraceBothSameGridBatched: the same bits. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceReferenceBatched(const RenderContext & c, const PixelRay & r, Accumulator & accOut, uint64_t & samplesOut)
{
  Accumulator acc = accOut;
  uint64_t samples = 0;
  const long term = TraceReferenceBatchedLoop<Color, Shade>(c, r, acc, samples);
  accOut = acc;
  samplesOut += samples;
  return term;
}

/** The loop of TraceBothSameGridBatched (OwnGrid false) and TraceBothBatched (true), on its
 * caller's locals. With OwnGrid the dependent's cells are located in its own index space, for
 * the lanes in its domain that its cells in the reference's layout (DependentMappedGrid) and its
 * own cells both say may be visible; everything else is the loop on one voxel grid. */
template <bool Color, bool Shade, bool OwnGrid>
__attribute__((target("avx2"))) DEPVR_INLINE long
TraceBothSameGridBatchedLoop(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep,
                             uint64_t & refSamples, uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * pairGrid = c.PairGrid;
  const unsigned long * blocks = pairGrid->GetBlocksPerAxis();
  // The flags as raw arrays: through the grids they were loaded again for every lane.
  const uint8_t * refEmpty = refGrid->GetEmptyFlags();
  const uint8_t * pairEmpty = pairGrid->GetEmptyFlags();
  const uint64_t * refCells = refGrid->GetCellFlags();
  // The dependent's cells in the reference's layout: its own grid's on one voxel grid.
  const uint64_t * depCells = (OwnGrid ? c.DependentMappedGrid : c.DependentGrid)->GetCellFlags();
  const BatchGrid batchGrid(c.Reference, blocks);
  const BatchGrid depBatch(c.Dependent, blocks); // OwnGrid only (its lanes' blocks unused)
  const uint64_t * ownCells = OwnGrid && c.DependentOwnCells ? c.DependentOwnCells->GetCellFlags() : nullptr;
  CellBatch d{}; // OwnGrid: the dependent's cells and values (slot 0), where located
  // Where the tables compute positions in float, four wide lanes get them at once.
  const ClassificationTable & refTable = *c.ReferenceTable;
  const ClassificationTable & depTable = *c.DependentTable;
  const bool refPositions = refTable.HasFloatPositions();
  const bool depPositions = depTable.HasFloatPositions();
  // On one voxel grid the dependent's domain is the reference's (SetUpRay; the caller checks):
  // it is active at every sample until it is opaque. On its own grid, from the end of its domain
  // on it is done as well (the leaps then follow the reference alone).
  bool dependentDone = OwnGrid && r.DependentFirst > r.DependentLast;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  CellBatch b;
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      // Samples k .. k+3 at once; lanes after a leap, the end or the termination are dropped
      // (lanes past the ray's end are clamped into the domain, so their reads stay inside).
      LocateBatch(batchGrid, r.ReferenceSamples.Origin, r.ReferenceSamples.Delta, k, b);
      const long n = std::min(4L, end - k + 1);
      // Which lanes sample which volume, up to the first lane in a block the ray leaps over.
      // (A cell's bit is clear in an empty block: no block flag to test.)
      unsigned int refLanes = 0, depLanes = 0;
      const long lanes =
        ScanLanes(b, n, dependentDone ? refEmpty : pairEmpty, [&](long l, std::size_t, unsigned long base) {
          refLanes |= (EmptySpaceGrid::IsCellBitSet(refCells, base) ? 1u : 0u) << l;
          depLanes |= (!dependentDone && EmptySpaceGrid::IsCellBitSet(depCells, base) ? 1u : 0u) << l;
        });
      // The reference four lanes wide where two or more lanes sample it, else lane by lane. The
      // dependent four wide wherever a lane samples it: a single lane's scalar interpolation and
      // cell cost about as much, and the branch on how many lanes there are was mispredicted.
      const bool refWide = (refLanes & (refLanes - 1)) != 0;
      const bool refTabled = refWide && refPositions;
      if (refWide)
      {
        TrilinearBatch(c.Reference.Data, c.Reference.Next, b, 0);
        if (refTabled)
        {
          refTable.PositionsOf(b.Value[0], b.TableIndex[0], b.TableFraction[0], b.Finite[0]);
        }
      }
      if (OwnGrid && depLanes)
      {
        // The lanes inside the dependent's domain (TraceBoth's dependentActive), and there, while
        // the grid in the reference's layout has only its blocks (a classification's first
        // frame), those whose own cell is visible. (With the fine cells, testing the own cells as
        // well skipped 1% more of the real pair's samples and cost 2 to 3% more time.)
        const long first = std::max(0L, r.DependentFirst - k), last = std::min(3L, r.DependentLast - k);
        depLanes &= last < first ? 0u : ((2u << last) - 1u) & ~((1u << first) - 1u);
        if (depLanes)
        {
          LocateBatch(depBatch, r.DependentSamples.Origin, r.DependentSamples.Delta, k, d);
          if (ownCells)
          {
            for (unsigned int todo = depLanes; todo != 0; todo &= todo - 1)
            {
              const int lane = __builtin_ctz(todo);
              depLanes &= EmptySpaceGrid::IsCellBitSet(ownCells, static_cast<unsigned long>(d.Base[lane]))
                            ? ~0u
                            : ~(1u << lane);
            }
          }
        }
      }
      // Where the dependent's values and positions are: in the reference's batch on one grid.
      CellBatch & db = OwnGrid ? d : b;
      const int ds = OwnGrid ? 0 : 1;
      const bool depTabled = depLanes != 0 && depPositions;
      if (depLanes)
      {
        // One grid: the reference's offsets.
        TrilinearBatch(c.Dependent.Data, OwnGrid ? c.Dependent.Next : c.Reference.Next, db, ds);
        if (depTabled)
        {
          depTable.PositionsOf(db.Value[ds], db.TableIndex[ds], db.TableFraction[ds], db.Finite[ds]);
        }
      }
      // The reference's lanes first, then the dependent's before the lane where the reference
      // turns opaque: the two accumulators are independent, so each gets the samples the
      // lane-by-lane order gives it, in that order, without a branch per lane on which volume
      // it samples.
      long term = -1;
      unsigned int depTodo = depLanes; // clear once the dependent is opaque (the scan above)
      for (unsigned int todo = refLanes; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        ++refSamples;
        const long kl = k + lane;
        if (BatchedReferenceSample<Color, Shade>(c, r, kl, b, lane, refWide, refTabled, cell, ref, gradients))
        {
          term = kl;
          depTodo &= (1u << lane) - 1u;
          break;
        }
      }
      for (unsigned int todo = depTodo; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        const long kl = k + lane;
        ++depSamples;
        if (depTabled)
        {
          // A value that is not finite is empty (DependentSampleOf).
          dependentDone = ((db.Finite[ds] >> lane) & 1u)
                            ? DependentSampleAt(c, r, kl, static_cast<unsigned int>(db.TableIndex[ds][lane]),
                                                db.TableFraction[ds][lane], dep)
                            : dep.A >= c.Threshold;
        }
        else
        {
          dependentDone = DependentSampleOf(c, r, kl, db.Value[ds][lane], dep);
        }
        if (dependentDone)
        {
          break;
        }
      }
      if (term >= 0)
      {
        return term;
      }
      long next = k + lanes;
      if (lanes < n)
      {
        // Lane `lanes` lies in a block the ray leaps over. Its leap follows the dependent's state
        // there, as the scalar loop's does; the pair's block being empty implies the reference's.
        const long kl = k + lanes;
        b.CellAt(static_cast<int>(lanes), cell);
        next = NextSampleAfterBlock(dependentDone ? *refGrid : *pairGrid, r.Reference, cell, s.T0, s.InvStep, kl);
      }
      k = next;
      if (OwnGrid && k > r.DependentLast)
      {
        dependentDone = true; // past the dependent's domain
      }
    }
  }
  return -1;
}

/** TraceBothSameGrid four samples at a time (AVX2): the samples' cells and both volumes'
 * values are computed four lanes wide, then the same samples as TraceBothSameGrid's are
 * composited in the same order with the same operations, so the picture is the same bit for bit
 * (its leaps may differ where the dependent turns opaque inside a batch, over samples of opacity 0
 * either way). RenderContext::Batched says when it applies. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceBothSameGridBatched(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                         uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  if (r.DependentFirst != 0 || r.DependentLast != r.Samples.Last)
  {
    // The loop takes the dependent's domain to be the reference's, as SetUpRay makes it on one
    // voxel grid; anything else gets the general loop.
    return TraceBothSameGridRay(c, r, Color, Shade, refOut, depOut, refSamplesOut, depSamplesOut);
  }
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothSameGridBatchedLoop<Color, Shade, false>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}

/** TraceBoth four samples at a time (AVX2), each volume on its own grid (a dependent through a
 * rigid or affine transform): both volumes' cells are located four lanes wide in their own index
 * spaces (the transform maps the ray to a straight line there, set up once per ray). The ray
 * leaps over the pair's grid in the reference's layout (the dependent's through MapFrom), as on
 * one voxel grid, and the samples of TraceBoth are composited in the same order with the same
 * operations but those of the dependent that its cells in the reference's layout show to have
 * opacity 0, so the picture is the same bit for bit with fewer dependent samples.
 * RenderContext::BatchedOwnGrid says when it applies (PairGrid and DependentMappedGrid set). */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceBothBatched(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                 uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothSameGridBatchedLoop<Color, Shade, true>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}
} // namespace

long
TraceReferenceRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & acc,
                         uint64_t & samples)
{
  return shade ? TraceReferenceBatched<true, true>(c, r, acc, samples)
               : (color ? TraceReferenceBatched<true, false>(c, r, acc, samples) : TraceReferenceBatched<false, false>(c, r, acc, samples));
}

long
TraceBothSameGridRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
                            Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples)
{
  return shade ? TraceBothSameGridBatched<true, true>(c, r, ref, dep, refSamples, depSamples)
               : (color ? TraceBothSameGridBatched<true, false>(c, r, ref, dep, refSamples, depSamples)
                        : TraceBothSameGridBatched<false, false>(c, r, ref, dep, refSamples, depSamples));
}


long
TraceBothRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
                    Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples)
{
  return shade ? TraceBothBatched<true, true>(c, r, ref, dep, refSamples, depSamples)
               : (color ? TraceBothBatched<true, false>(c, r, ref, dep, refSamples, depSamples)
                        : TraceBothBatched<false, false>(c, r, ref, dep, refSamples, depSamples));
}

} // namespace detail
} // namespace depvr
