#ifndef depvrEmptySpaceGrid_h
#define depvrEmptySpaceGrid_h

#include "depvrClassificationTable.h"
#include "depvrRayKernel.h"
#include <cstdint>
#include <vector>

namespace depvr
{
namespace detail
{
/** \brief Min/max of each block of kBlock^3 cells of a volume, and which blocks a transfer
 * function makes fully transparent.
 *
 * A block's range covers every voxel that trilinear interpolation inside its cells can read (its
 * cells' corners), so any sample in an empty block has opacity exactly 0 and leaping over it
 * changes no bit of the picture. The min/max grid depends on the volume only and is built once;
 * Classify is O(blocks) with a prefix count over the table, so changing the transfer function
 * costs well under a millisecond.
 *
 * Classify also stores, per empty block, its chessboard distance d (in blocks) to the nearest
 * non-empty block: the cube of (2d - 1)^3 blocks around it is empty, so a ray leaps out of that
 * cube at once ("proximity clouds", Cohen and Sheffer 1994) instead of block by block; across the
 * empty space around a head that is a few leaps per ray instead of twenty or thirty.
 *
 * Inside visible blocks, Classify also keeps one bit per cell (0.9 MB for 181 x 217 x 181 voxels,
 * 16 MB for 512^3): clear
 * where the cell's eight corners lie in one run of zero-opacity table entries. Near a brain's
 * surface two thirds of the samples in visible blocks are transparent (sulci, the CSF band); the
 * renderer skips each of them with one bit test instead of interpolating and classifying it.
 * \ingroup depvrRendering
 */
class EmptySpaceGrid
{
public:
  /** Cells per block and axis (4). */
  static constexpr long kBlock = 4; // cells per block and axis
  static_assert(kBlock == 4, "LocateBatch (depvrRayKernel.h) finds blocks by a shift of 2");

  /** The min/max of each block of `volume`, whose voxels run x fastest (Stride[0] == 1). */
  void
  Build(const VolumeView & volume);

  /** Marks the blocks whose value range the table maps to opacity 0 everywhere, and the cells
   * of the other blocks whose corners it does (read from `volume`, the volume given to Build);
   * returns at once when the table's zero-opacity entries are those of the previous call. */
  void
  Classify(const ClassificationTable & table, const VolumeView & volume);

  /** The grid of a pair of volumes on one voxel grid: a block is empty where it is empty in both
   * classified grids a and b (which must have the same size). Recomputed only when either of
   * them was classified anew since the last call. */
  void
  Combine(const EmptySpaceGrid & a, const EmptySpaceGrid & b);

  /** The grid of a dependent on its own grid (`dependent`, classified in `own`) in the block and
   * cell layout of another volume (`layout`, the reference), where map takes the layout's
   * continuous indices to the dependent's: q = map[.][0..2] p + map[.][3]. A cell of the layout
   * is visible where a sample in it may have a dependent opacity above 0 (bounded by the
   * dependent's trilinear interpolation over the box its cell maps onto), a block where one of its
   * cells is; so the single pass skips the dependent as finely as on the reference's voxel grid,
   * and Combine and one footprint serve both volumes. Conservative: every sample of opacity
   * above 0 lies in a visible cell. The layout's voxels run x fastest (Stride[0] == 1), as for
   * the four-sample batches that use this grid. The first call for a classification (of `own`)
   * and map classifies the blocks only, every cell of a visible block kept visible (1 to 2% of the
   * cells' tests' time, which a single picture would not win back); the second call the cells
   * too (HasFineCells), as the footprint finds its surface cells; later calls return at once. */
  void
  MapFrom(const EmptySpaceGrid & own, const VolumeView & dependent, const VolumeView & layout, const double map[3][4],
          const ClassificationTable & table);

  /** After MapFrom: whether its cells were classified one by one (else a visible block's cells
   * are all visible). */
  bool
  HasFineCells() const
  {
    return m_MappedFine;
  }

  /** Whether Build has run (on a non-empty volume). */
  bool
  IsBuilt() const
  {
    return !m_Min.empty();
  }

  /** Whether the block containing cell c is empty (Distance(c) != 0). */
  bool
  IsEmpty(const Cell & c) const
  {
    return Distance(c) != 0;
  }

  /** Linear index of the block containing cell c: grids of one voxel grid share it. */
  std::size_t
  BlockOf(const Cell & c) const
  {
    const unsigned long bx = static_cast<unsigned long>(c.I[0]) / kBlock;
    const unsigned long by = static_cast<unsigned long>(c.I[1]) / kBlock;
    const unsigned long bz = static_cast<unsigned long>(c.I[2]) / kBlock;
    return bx + m_BlocksU[0] * (by + m_BlocksU[1] * bz);
  }

  /** Whether the block of linear index `block` (BlockOf) is empty. */
  bool
  IsEmptyAt(std::size_t block) const
  {
    return m_Empty[block] != 0;
  }

  /** False when every sample in cell c has opacity 0 (the cell's eight corners lie in a range
   * the table maps to 0): then skipping that one sample changes nothing. Classified grids only
   * (not Combine's). */
  bool
  IsCellVisible(const Cell & c) const
  {
    return IsCellBitSet(m_CellVisible.data(), static_cast<unsigned long>(c.Base));
  }

  /** The bit of the cell whose first voxel is at index `base` in cell flags (GetCellFlags). */
  static bool
  IsCellBitSet(const uint64_t * flags, unsigned long base)
  {
    return ((flags[base >> 6] >> (base & 63)) & 1u) != 0;
  }

  /** The empty flags (IsEmptyAt) and the cell bits (IsCellBitSet) as arrays. The cells of an
   * empty block have their bits clear, so a set bit also says the block is not empty. */
  const uint8_t *
  GetEmptyFlags() const
  {
    return m_Empty.data();
  }
  /** The cell bits (IsCellBitSet), one per cell at the index of its first voxel. */
  const uint64_t *
  GetCellFlags() const
  {
    return m_CellVisible.data();
  }
  /** The 64-bit words of GetCellFlags: none in a grid that was not classified (Combine's). */
  std::size_t
  GetNumberOfCellFlagWords() const
  {
    return m_CellVisible.size();
  }

  /** Blocks along x and y, for LocateBatch. */
  const unsigned long *
  GetBlocksPerAxis() const
  {
    return m_BlocksU;
  }

  /** Changes whenever the empty flags may have changed (Build, Classify, Combine). */
  unsigned long
  GetVersion() const
  {
    return m_Version;
  }

  /** Blocks per axis. */
  long
  GetNumberOfBlocks(int axis) const
  {
    return m_Blocks[axis];
  }

  /** Whether block (bx, by, bz) is empty. */
  bool
  IsBlockEmpty(long bx, long by, long bz) const
  {
    return m_Empty[static_cast<std::size_t>(bx + m_Blocks[0] * (by + m_Blocks[1] * bz))] != 0;
  }

  /** 0 for a block with something visible, else the chessboard distance in blocks to the
   * nearest such block (at most kMaxDistance). */
  unsigned int
  Distance(const Cell & c) const
  {
    return m_Empty[BlockOf(c)];
  }

  /** Ray parameter where the ray r leaves the cube of blocks within chessboard distance
   * d - 1 of the block containing cell c (d = 1: that block alone). */
  __attribute__((always_inline)) double
  CubeExit(const IndexRay & r, const Cell & c, unsigned int d) const
  {
    const long reach = static_cast<long>(d);
    double exit = HUGE_VAL;
    for (int a = 0; a < 3; ++a)
    {
      const long block = c.I[a] / kBlock;
      // The reciprocal is off by an ulp at most: far inside the callers' tolerance.
      if (r.B[a] > 0.0)
      {
        const double face = static_cast<double>((block + reach) * kBlock);
        exit = std::min(exit, (face - r.A[a]) * r.InvB[a]);
      }
      else if (r.B[a] < 0.0)
      {
        const double face = static_cast<double>((block - reach + 1) * kBlock);
        exit = std::min(exit, (face - r.A[a]) * r.InvB[a]);
      }
    }
    return exit;
  }

  /** The largest distance Distance stores, in blocks (255). */
  static constexpr unsigned int kMaxDistance = 255;

  /** Whether the last Classify cleared any cell of a visible block. */
  bool
  HasTransparentCells() const
  {
    return m_AnyTransparentCell;
  }

  /** Fraction of blocks marked empty by the last Classify or Combine. */
  double
  EmptyFraction() const
  {
    return m_EmptyFraction;
  }

private:
  long m_Blocks[3]{ 0, 0, 0 };
  unsigned long m_BlocksU[3]{ 0, 0, 0 };
  std::vector<float> m_Min;
  std::vector<float> m_Max;
  std::vector<uint8_t> m_HasNaN;
  std::vector<uint8_t> m_Empty; // 0: visible; else the chessboard distance to a visible block
  std::vector<uint64_t> m_CellVisible; // one bit per cell, at the index of its first voxel
  bool m_AnyTransparentCell{ false };

  // What the last Classify saw: the same table again changes nothing.
  bool m_Classified{ false };
  unsigned long m_Version{ 0 }; // incremented whenever the empty flags change
  const EmptySpaceGrid * m_CombinedFrom[2]{ nullptr, nullptr };
  unsigned long m_CombinedVersions[2]{ 0, 0 };
  std::vector<uint8_t> m_ClassifiedOpaque;
  double m_ClassifiedLower{ 0.0 };
  double m_ClassifiedUpper{ 0.0 };

  double m_EmptyFraction{ 0.0 };

  // What the last MapFrom saw.
  const EmptySpaceGrid * m_MappedFrom{ nullptr };
  unsigned long m_MappedVersion{ 0 };
  const float * m_MappedData{ nullptr };
  long m_MappedLayout[3]{ 0, 0, 0 };
  double m_MappedMap[3][4]{};
  bool m_MappedFine{ false };

  /** The cell flags of the visible blocks; opaque[i] says whether table entry i is. */
  void
  ClassifyCells(const ClassificationTable & table, const VolumeView & volume, const std::vector<uint8_t> & opaque);

  /** The distances, and the empty fraction, from the empty flags. */
  void
  ComputeDistances();
};

/** First sample index after leaving the empty cube around the block of cell c, an empty block
 * (never <= k). Samples before the exit lie in empty blocks, so skipping them changes nothing. */
inline __attribute__((always_inline)) long
NextSampleAfterBlock(const EmptySpaceGrid & grid, const IndexRay & r, const Cell & c, double t0, double inverseStep,
                     long k)
{
  const unsigned int d = grid.Distance(c);
  const double exit = grid.CubeExit(r, c, d > 0 ? d : 1);
  // The tolerance lands early rather than late: a sample before the exit is merely located again.
  const double next = Ceil((exit - t0) * inverseStep - 1e-9);
  if (!(next > static_cast<double>(k)))
  {
    return k + 1;
  }
  return next > 1e15 ? static_cast<long>(1e15) : static_cast<long>(next);
}

} // namespace detail
} // namespace depvr

#endif
