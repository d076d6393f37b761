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
 */
class EmptySpaceGrid
{
public:
  static constexpr long kBlock = 8; // cells per block and axis

  void
  Build(const VolumeView & volume);

  /** Marks the blocks whose value range the table maps to opacity 0 everywhere. */
  void
  Classify(const ClassificationTable & table);

  bool
  IsBuilt() const
  {
    return !m_Min.empty();
  }

  bool
  IsEmpty(const Cell & c) const
  {
    // Cell indices are never negative: shifts, not signed divisions.
    const unsigned long bx = static_cast<unsigned long>(c.I[0]) / kBlock;
    const unsigned long by = static_cast<unsigned long>(c.I[1]) / kBlock;
    const unsigned long bz = static_cast<unsigned long>(c.I[2]) / kBlock;
    return m_Empty[bx + m_BlocksU[0] * (by + m_BlocksU[1] * bz)] != 0;
  }

  /** Ray parameter where the ray r leaves the block containing cell c. */
  double
  BlockExit(const IndexRay & r, const Cell & c) const
  {
    double exit = HUGE_VAL;
    for (int a = 0; a < 3; ++a)
    {
      if (r.B[a] > 0.0)
      {
        const double face = static_cast<double>((c.I[a] / kBlock + 1) * kBlock);
        exit = std::min(exit, (face - r.A[a]) / r.B[a]);
      }
      else if (r.B[a] < 0.0)
      {
        const double face = static_cast<double>((c.I[a] / kBlock) * kBlock);
        exit = std::min(exit, (face - r.A[a]) / r.B[a]);
      }
    }
    return exit;
  }

  /** Fraction of blocks marked empty by the last Classify. */
  double
  EmptyFraction() const;

private:
  long m_Blocks[3]{ 0, 0, 0 };
  unsigned long m_BlocksU[3]{ 0, 0, 0 };
  std::vector<float> m_Min;
  std::vector<float> m_Max;
  std::vector<uint8_t> m_HasNaN;
  std::vector<uint8_t> m_Empty;
};

/** First sample index after leaving the block of cell c (never <= k). */
inline long
NextSampleAfterBlock(const EmptySpaceGrid & grid, const IndexRay & r, const Cell & c, double t0, double step, long k)
{
  const double exit = grid.BlockExit(r, c);
  const double next = std::ceil((exit - t0) / step - 1e-9);
  if (!(next > static_cast<double>(k)))
  {
    return k + 1;
  }
  return next > 1e15 ? static_cast<long>(1e15) : static_cast<long>(next);
}

} // namespace detail
} // namespace depvr

#endif
