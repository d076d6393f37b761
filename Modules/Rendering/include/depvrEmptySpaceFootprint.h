#ifndef depvrEmptySpaceFootprint_h
#define depvrEmptySpaceFootprint_h

#include "depvrCamera.h"
#include "depvrEmptySpaceGrid.h"
#include <cmath>
#include <cstdint>
#include <vector>

namespace depvr {
namespace detail {
/** \brief Per pixel of an orthographic frame, a depth before which its ray meets no visible
 * block (or cell) of a grid.
 *
 * Only the visible blocks with an empty or missing neighbour one step back along the rays (a
 * step of 0 or -sign(d_a) per index axis a, d the rays' index direction) can be the first visible
 * block on a ray (consecutive blocks along a line are such neighbours, and rays start on the
 * domain's faces). Each is splatted on the pixels whose rays cross the screen rectangle
 * around its eight corners (to 1e-6 pixel), at the depth of its nearest corner. A ray meets a box
 * only inside its rectangle and not before its nearest corner, so every sample in front of the
 * pixel's depth lies in an empty block and the ray starts there: rays pay no leaps for the space
 * in front of the object, and rays beside it none at all. Nothing that is composited changes.
 *
 * With cell grids the depths come from cells instead: a first visible block often starts with
 * transparent cells. The first visible cell on a ray has an invisible or missing neighbour one
 * step back along the ray (a step of 0 or sign(d_a) per index axis a), so per frame only those
 * cells are splatted, at their nearest corner.
 *
 * The same holds at the far end: the last visible block on a ray has an empty or missing
 * neighbour one step ahead, and the ray leaves it before its farthest corner. So each pixel also
 * keeps the largest far-corner depth of those blocks splatted on it, and rays stop there instead of
 * leaping through the empty space behind the object to the domain's far face.
 * \ingroup depvrRendering
 */
class EmptySpaceFootprint
{
public:
  /** Splats the grid's visible surface blocks of volume v (index map idx = M p + O). With
   * `cells` (and `moreCells`: grids of v's voxel grid whose cell bits, together, say which
   * cells are visible), the depths come from the visible cells with an invisible or missing
   * neighbour instead: a ray's first visible block often starts with transparent cells. They
   * are found on the second call for the same classification: a single picture keeps the
   * blocks' depths.
   * `parallel` runs the cells' search on two threads, and their splat on a second thread beside
   * the blocks' splat, joined by the calling thread when that is done. `vectorize` projects four
   * cells at once where the CPU has AVX2: the same depths bit for bit. */
  void Compute(const EmptySpaceGrid & grid, const VolumeView & v, const CameraFrame & frame,
               const EmptySpaceGrid * cells = nullptr, const EmptySpaceGrid * moreCells = nullptr,
               bool parallel = false, bool vectorize = true);

  /** The number of surface cells the depths come from (0 without cells). */
  std::size_t GetNumberOfSurfaceCells() const { return m_CellsUsable ? m_CellX.size() : 0; }

  /** Lower bound of the ray parameter t (ray o + t d of RayOrigin) at which the pixel's ray
   * can meet a visible block (with cell grids: a visible cell); +inf when it meets none. */
  double Depth(unsigned int column, unsigned int row) const
  {
    return static_cast<double>(m_Depth[static_cast<std::size_t>(row) * m_Width + column]);
  }

  /** False when the pixel's ray meets no visible block (or cell): it has no sample to
   * composite. */
  bool
  Meets(unsigned int column, unsigned int row) const
  {
    return m_Depth[static_cast<std::size_t>(row) * m_Width + column] < HUGE_VALF;
  }

  /** Upper bound of the ray parameter t after which the pixel's ray meets no visible block;
   * -inf when it meets none. */
  double Exit(unsigned int column, unsigned int row) const
  {
    return static_cast<double>(m_Exit[static_cast<std::size_t>(row) * m_Width + column]);
  }

  /** Last sample index k that may lie in a visible block (-1: none), at most `last`. */
  long LastSample(unsigned int column, unsigned int row, double t0, double inverseStep, long last) const
  {
    const double exit = Exit(column, row);
    if (!(exit > -HUGE_VAL)) {
      return -1;
    }
    // One sample later than the bound, as FirstSample is one earlier.
    const double k = Ceil((exit - t0) * inverseStep) + 1.0;
    return k < 0.0 ? -1 : (k >= static_cast<double>(last) ? last : static_cast<long>(k));
  }

  /** First sample index k (of t_k = t0 + k step) that may lie in a visible block. */
  long FirstSample(unsigned int column, unsigned int row, double t0, double inverseStep, long last) const
  {
    const double depth = Depth(column, row);
    if (!(depth < HUGE_VAL)) {
      return last + 1;
    }
    // One sample earlier than the bound: rounding of positions stays far inside a step.
    const double k = Floor((depth - t0) * inverseStep) - 1.0;
    return k <= 0.0 ? 0 : (k > static_cast<double>(last) ? last + 1 : static_cast<long>(k));
  }

private:
  unsigned int m_Width{ 0 };
  unsigned int m_Height{ 0 };
  std::vector<float> m_Depth; // rounded down from double: half the memory, never later
  std::vector<float> m_Exit;  // rounded up: never earlier
  std::vector<float> m_MoreDepth; // the calling thread's share of the cells' depths, merged into m_Depth
  // Floats after the last pixel of m_Depth and m_MoreDepth, which the cells' splat reads and
  // writes back unchanged: it takes four pixels of a row at a time.
  static constexpr std::size_t kRowPadding = 3;
  // The surface blocks (x, y, z) of the grid last seen: they change with the classification,
  // not with the view.
  const EmptySpaceGrid * m_SurfaceOf{ nullptr };
  unsigned long m_SurfaceVersion{ 0 };
  struct SurfaceBlock
  {
    long X, Y, Z;
    uint32_t Hidden; // bit NeighbourBit(dx, dy, dz): that neighbour is empty or missing
  };
  std::vector<SurfaceBlock> m_Surface;
  // The surface cells (x, y, z) of the cell grids last seen, and whether they could be found.
  bool UpdateSurfaceCells(const VolumeView & v, const EmptySpaceGrid & cells, const EmptySpaceGrid * moreCells,
                          bool parallel);
  const EmptySpaceGrid * m_CellsOf[2]{ nullptr, nullptr };
  unsigned long m_CellsVersion[2]{ 0, 0 };
  bool m_CellsBuilt{ false }; // the list was made for these grids (on their second frame)
  bool m_CellsUsable{ false };
  struct SurfaceCell
  {
    uint16_t X, Y, Z;
    uint32_t Hidden; // bit NeighbourBit(dx, dy, dz): that neighbour is invisible or missing
  };
  static constexpr int
  NeighbourBit(long dx, long dy, long dz)
  {
    return static_cast<int>((dz + 1) * 9 + (dy + 1) * 3 + (dx + 1));
  }
  // The surface cells, one array per field: the splat reads four cells' coordinates at once.
  std::vector<uint16_t> m_CellX, m_CellY, m_CellZ;
  std::vector<uint32_t> m_CellHidden;
  void ClearSurfaceCells();
};

} // namespace detail
} // namespace depvr

#endif
