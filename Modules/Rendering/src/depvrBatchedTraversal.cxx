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

/** The loop of TraceBothSameGridBatched, on its caller's locals. */
template <bool Color, bool Shade>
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
  const uint64_t * depCells = c.DependentGrid->GetCellFlags();
  const BatchGrid batchGrid(c.Reference, blocks);
  // Where the tables compute positions in float, four wide lanes get them at once.
  const ClassificationTable & refTable = *c.ReferenceTable;
  const ClassificationTable & depTable = *c.DependentTable;
  const bool refPositions = refTable.HasFloatPositions();
  const bool depPositions = depTable.HasFloatPositions();
  // On one voxel grid the dependent's domain is the reference's (SetUpRay; the caller checks):
  // it is active at every sample until it is opaque.
  bool dependentDone = false;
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
      const bool depTabled = depLanes != 0 && depPositions;
      if (depLanes)
      {
        TrilinearBatch(c.Dependent.Data, c.Reference.Next, b, 1); // one grid: the reference's offsets
        if (depTabled)
        {
          depTable.PositionsOf(b.Value[1], b.TableIndex[1], b.TableFraction[1], b.Finite[1]);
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
          dependentDone = ((b.Finite[1] >> lane) & 1u)
                            ? DependentSampleAt(c, r, kl, static_cast<unsigned int>(b.TableIndex[1][lane]),
                                                b.TableFraction[1][lane], dep)
                            : dep.A >= c.Threshold;
        }
        else
        {
          dependentDone = DependentSampleOf(c, r, kl, b.Value[1][lane], dep);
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
  const long term = TraceBothSameGridBatchedLoop<Color, Shade>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}

/** The loop of TraceBothBatched, on its caller's locals. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) DEPVR_INLINE long
TraceBothBatchedLoop(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep,
                     uint64_t & refSamples, uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * depGrid = c.DependentGrid; // nullptr: every dependent sample is taken
  const uint8_t * refEmpty = refGrid->GetEmptyFlags();
  const uint64_t * refCells = refGrid->GetCellFlags();
  const uint8_t * depEmpty = depGrid ? depGrid->GetEmptyFlags() : nullptr;
  const uint64_t * depCells = depGrid ? depGrid->GetCellFlags() : nullptr;
  static const unsigned long kNoBlocks[2] = { 1, 1 }; // blocks unused without a grid
  const BatchGrid refBatch(c.Reference, refGrid->GetBlocksPerAxis());
  const BatchGrid depBatch(c.Dependent, depGrid ? depGrid->GetBlocksPerAxis() : kNoBlocks);
  const ClassificationTable & refTable = *c.ReferenceTable;
  const ClassificationTable & depTable = *c.DependentTable;
  const bool refPositions = refTable.HasFloatPositions();
  const bool depPositions = depTable.HasFloatPositions();
  bool dependentDone = false;
  Cell refCell = CellOf(c.Reference), depCell = CellOf(c.Dependent);
  CellGradients gradients(c.Reference);
  CellBatch b, d{}; // the reference's cells and values, the dependent's (slot 0; set: read only where located)
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      const long n = std::min(4L, end - k + 1);
      LocateBatch(refBatch, r.ReferenceSamples.Origin, r.ReferenceSamples.Delta, k, b);
      // The lanes inside the dependent's domain while it is not opaque (TraceBoth's
      // dependentActive); its cells are located only when there is one (lanes outside its
      // domain are clamped into it, so their reads stay inside, and are dropped).
      unsigned int depActive = 0;
      if (!dependentDone)
      {
        for (long l = 0; l < n; ++l)
        {
          const long kl = k + l;
          depActive |= (kl >= r.DependentFirst && kl <= r.DependentLast ? 1u : 0u) << l;
        }
        if (depActive)
        {
          LocateBatch(depBatch, r.DependentSamples.Origin, r.DependentSamples.Delta, k, d);
        }
      }
      // Which lanes sample which volume, up to the first lane where both are empty (TraceBoth
      // leaps there). A cell's bit is clear in an empty block.
      unsigned int refLanes = 0, depLanes = 0;
      long lanes = n;
      bool laneDepEmpty = true;
      for (long l = 0; l < n; ++l)
      {
        const bool refIsEmpty = refEmpty[static_cast<std::size_t>(b.Block[l])] != 0;
        const bool active = (depActive >> l) & 1u;
        const bool depIsEmpty = !active || (depEmpty && depEmpty[static_cast<std::size_t>(d.Block[l])] != 0);
        if (refIsEmpty && depIsEmpty)
        {
          lanes = l;
          laneDepEmpty = active;
          break;
        }
        refLanes |= (EmptySpaceGrid::IsCellBitSet(refCells, static_cast<unsigned long>(b.Base[l])) ? 1u : 0u) << l;
        depLanes |= (!depIsEmpty && (!depCells || EmptySpaceGrid::IsCellBitSet(
                                                   depCells, static_cast<unsigned long>(d.Base[l])))
                       ? 1u
                       : 0u)
                    << l;
      }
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
      const bool depTabled = depLanes != 0 && depPositions;
      if (depLanes)
      {
        TrilinearBatch(c.Dependent.Data, c.Dependent.Next, d, 0);
        if (depTabled)
        {
          depTable.PositionsOf(d.Value[0], d.TableIndex[0], d.TableFraction[0], d.Finite[0]);
        }
      }
      // As TraceBothSameGridBatched: the reference's lanes, then the dependent's before the
      // lane where the reference turns opaque (the two accumulators are independent).
      long term = -1;
      unsigned int depTodo = depLanes;
      for (unsigned int todo = refLanes; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        ++refSamples;
        const long kl = k + lane;
        if (BatchedReferenceSample<Color, Shade>(c, r, kl, b, lane, refWide, refTabled, refCell, ref, gradients))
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
          dependentDone = ((d.Finite[0] >> lane) & 1u)
                            ? DependentSampleAt(c, r, kl, static_cast<unsigned int>(d.TableIndex[0][lane]),
                                                d.TableFraction[0][lane], dep)
                            : dep.A >= c.Threshold;
        }
        else
        {
          dependentDone = DependentSampleOf(c, r, kl, d.Value[0][lane], dep);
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
        // Both volumes are empty at lane `lanes`: TraceBoth's leap from there.
        const long kl = k + lanes;
        b.CellAt(static_cast<int>(lanes), refCell);
        next = NextSampleAfterBlock(*refGrid, r.Reference, refCell, s.T0, s.InvStep, kl);
        if (laneDepEmpty && !dependentDone)
        {
          d.CellAt(static_cast<int>(lanes), depCell);
          next = std::min(next, NextSampleAfterBlock(*depGrid, r.Dependent, depCell, s.T0, s.InvStep, kl));
        }
        else if (!dependentDone && kl < r.DependentFirst)
        {
          next = std::min(next, r.DependentFirst);
        }
        next = std::max(next, kl + 1);
      }
      k = next;
    }
  }
  return -1;
}

/** TraceBoth four samples at a time (AVX2), each volume on its own grid (a dependent through a
 * rigid or affine transform): both volumes' cells are located four lanes wide in their own index
 * spaces (the transform maps the ray to a straight line there, set up once per ray), and the same
 * samples as TraceBoth's are composited in the same order with the same operations, so the
 * picture is the same bit for bit. RenderContext::BatchedOwnGrid says when it applies. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceBothBatched(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                 uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothBatchedLoop<Color, Shade>(c, r, ref, dep, refSamples, depSamples);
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
