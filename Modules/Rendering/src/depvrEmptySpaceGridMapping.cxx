// EmptySpaceGrid::MapFrom: a dependent on its own grid (through a rigid or affine transform)
// classified in the reference's block and cell layout, so that the single pass skips it as finely
// as a dependent resampled onto the reference's voxel grid, and one footprint serves both.
#include "depvrEmptySpaceGrid.h"
#include "depvrZeroRuns.h"

#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <cmath>
#include <limits>

namespace depvr
{
namespace detail
{
namespace
{
// The layout's cells are boxes [i, i + 1] of continuous index; a sample located in one lies in it
// up to the layout's kFaceTolerance, and its dependent position, computed from the world point,
// differs from the map's by rounding (1e-12 of an index): far inside this pad.
constexpr double kPad = 1e-6;

/** The dependent's voxels and cell bits as the mapping reads them. */
struct Source
{
  const VolumeView & V;

  /** Cell index along axis a of continuous index x (LocateCellIndex's, for x in the domain). */
  long
  CellIndex(int a, double x) const
  {
    const long i = static_cast<long>(std::floor(x));
    return i < 0 ? 0 : (i > V.Hi[a] ? V.Hi[a] : i);
  }

  /** Min and max of the voxels that samples in the box [lo, hi] (inside the domain) read;
   * false when one of them is not finite. */
  bool
  VoxelRange(const double lo[3], const double hi[3], float & low, float & high) const
  {
    long i0[3], i1[3];
    for (int a = 0; a < 3; ++a)
    {
      i0[a] = CellIndex(a, lo[a]);
      i1[a] = std::min(CellIndex(a, hi[a]) + 1, V.Size[a] - 1);
    }
    low = std::numeric_limits<float>::infinity();
    high = -low;
    bool finite = true;
    for (long z = i0[2]; z <= i1[2]; ++z)
      for (long y = i0[1]; y <= i1[1]; ++y)
      {
        const float * row = V.Data + y * V.Stride[1] + z * V.Stride[2];
        for (long x = i0[0]; x <= i1[0]; ++x)
        {
          const float v = row[x * V.Stride[0]];
          finite = finite && std::isfinite(v);
          low = std::min(low, v);
          high = std::max(high, v);
        }
      }
    return finite;
  }

  /** Trilinear interpolation in double at q (inside the domain); false when a voxel read is not
   * finite. */
  bool
  Value(const double q[3], double & value) const
  {
    long base = 0;
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const long i = CellIndex(a, q[a]);
      f[a] = std::min(1.0, std::max(0.0, q[a] - static_cast<double>(i)));
      base += i * V.Stride[a];
    }
    double corner[8];
    for (int c = 0; c < 8; ++c)
    {
      const float v = V.Data[base + ((c & 1) ? V.Next[0] : 0) + ((c & 2) ? V.Next[1] : 0) + ((c & 4) ? V.Next[2] : 0)];
      if (!std::isfinite(v))
      {
        return false;
      }
      corner[c] = v;
    }
    const double x0 = corner[0] + f[0] * (corner[1] - corner[0]), x1 = corner[2] + f[0] * (corner[3] - corner[2]);
    const double x2 = corner[4] + f[0] * (corner[5] - corner[4]), x3 = corner[6] + f[0] * (corner[7] - corner[6]);
    const double y0 = x0 + f[1] * (x1 - x0), y1 = x2 + f[1] * (x3 - x2);
    value = y0 + f[2] * (y1 - y0);
    return true;
  }
};

/** Whether a sample inside the dependent box [lo, hi] (inside its domain) may have an opacity
 * above 0. Cheapest tests first: the range of the voxels that samples in the box read (in one
 * zero run: every sample is transparent; meeting none: every sample is visible), the value at the
 * box's centre (visible: the cell is), then the bound of the trilinear interpolation over the box:
 * it is multilinear inside each cell, so over the box cut at the cells' faces its extremes are at
 * the pieces' corners. */
bool
MayBeVisible(const Source & s, const ZeroRuns & runs, const double lo[3], const double hi[3])
{
  float low, high;
  if (!s.VoxelRange(lo, hi, low, high))
  {
    return true; // a voxel that is not finite: kept visible, as the own grid keeps its cells
  }
  if (runs.Contain(low, high))
  {
    return false;
  }
  if (!runs.Meet(low, high))
  {
    return true;
  }
  const double centre[3] = { 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
  double v = 0.0;
  s.Value(centre, v); // finite: so are the voxels
  if (!runs.Contain(static_cast<float>(v), static_cast<float>(v)))
  {
    return true;
  }
  // The pieces' corners per axis: the box's ends and the cells' faces between them.
  constexpr int kMost = 4;
  double at[3][kMost];
  int count[3];
  for (int a = 0; a < 3; ++a)
  {
    count[a] = 0;
    at[a][count[a]++] = lo[a];
    for (long f = static_cast<long>(std::floor(lo[a])) + 1; static_cast<double>(f) < hi[a]; ++f)
    {
      if (count[a] == kMost - 1)
      {
        return true; // a box over many cells (a dependent finer than the layout): kept visible
      }
      at[a][count[a]++] = static_cast<double>(f);
    }
    at[a][count[a]++] = hi[a];
  }
  double mn = v, mx = v;
  for (int z = 0; z < count[2]; ++z)
    for (int y = 0; y < count[1]; ++y)
      for (int x = 0; x < count[0]; ++x)
      {
        const double q[3] = { at[0][x], at[1][y], at[2][z] };
        s.Value(q, v);
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
  // The renderer interpolates in float from float weights: within 1e-6 of the largest magnitude
  // among the voxels it reads; 1e-5 of it (Widen's margin) covers that.
  const double m = 1e-5 * std::max({ std::abs(static_cast<double>(low)), std::abs(static_cast<double>(high)), 1e-30 });
  const float wideLow = std::nextafter(static_cast<float>(mn - m), -std::numeric_limits<float>::infinity());
  const float wideHigh = std::nextafter(static_cast<float>(mx + m), std::numeric_limits<float>::infinity());
  return !runs.ContainWidened(wideLow, wideHigh);
}
} // namespace

void
EmptySpaceGrid::MapFrom(const EmptySpaceGrid & own, const VolumeView & dependent, const VolumeView & layout,
                        const double map[3][4], const ClassificationTable & table)
{
  bool same = m_MappedFrom == &own && m_MappedVersion == own.m_Version && m_MappedData == dependent.Data &&
              !m_Empty.empty();
  for (int i = 0; i < 3; ++i)
  {
    same = same && m_MappedLayout[i] == layout.Size[i];
    for (int j = 0; j < 4; ++j)
    {
      same = same && m_MappedMap[i][j] == map[i][j];
    }
  }
  if (same && m_MappedFine)
  {
    return;
  }
  const bool fine = same; // the second call for this classification and map
  m_MappedFine = fine;
  m_MappedFrom = &own;
  m_MappedVersion = own.m_Version;
  m_MappedData = dependent.Data;
  for (int i = 0; i < 3; ++i)
  {
    m_MappedLayout[i] = layout.Size[i];
    for (int j = 0; j < 4; ++j)
    {
      m_MappedMap[i][j] = map[i][j];
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    const long cells = std::max<long>(1, layout.Size[a] - 1);
    m_Blocks[a] = (cells + kBlock - 1) / kBlock;
    m_BlocksU[a] = static_cast<unsigned long>(m_Blocks[a]);
  }
  const std::size_t count = static_cast<std::size_t>(m_Blocks[0] * m_Blocks[1] * m_Blocks[2]);
  m_Min.clear();
  m_Max.clear();
  m_HasNaN.clear();
  m_Classified = false;
  m_Empty.assign(count, 1);
  const std::size_t voxels = static_cast<std::size_t>(layout.Size[0] * layout.Size[1] * layout.Size[2]);
  m_CellVisible.assign((voxels + 63) / 64, 0);
  m_AnyTransparentCell = true;

  const ZeroRuns runs(table, own.m_ClassifiedOpaque);
  const Source source{ dependent };
  // Half the extent of the box a layout box of half-widths w maps onto, per dependent axis.
  auto halfExtent = [&](int i, const double w[3]) {
    return std::abs(map[i][0]) * w[0] + std::abs(map[i][1]) * w[1] + std::abs(map[i][2]) * w[2] + kPad;
  };
  // The dependent box of the layout box centred at p with half-widths w, clipped to the domain;
  // false when it misses the domain.
  auto dependentBox = [&](const double p[3], const double w[3], double lo[3], double hi[3]) {
    for (int i = 0; i < 3; ++i)
    {
      const double centre = map[i][0] * p[0] + map[i][1] * p[1] + map[i][2] * p[2] + map[i][3];
      const double h = halfExtent(i, w);
      const double last = static_cast<double>(dependent.Size[i] - 1);
      lo[i] = std::max(0.0, centre - h);
      hi[i] = std::min(last, centre + h);
      if (lo[i] > hi[i])
      {
        return false;
      }
    }
    return true;
  };
  const double cellHalf[3] = { 0.5 + kPad, 0.5 + kPad, 0.5 + kPad };
  auto layer = [&](itk::SizeValueType layerIndex) {
    const long bz = static_cast<long>(layerIndex);
    for (long by = 0; by < m_Blocks[1]; ++by)
      for (long bx = 0; bx < m_Blocks[0]; ++bx)
      {
        const long b[3] = { bx, by, bz };
        long c0[3], cells[3];
        double p[3], w[3];
        for (int a = 0; a < 3; ++a)
        {
          c0[a] = b[a] * kBlock;
          cells[a] = std::min(c0[a] + kBlock - 1, layout.Hi[a]) - c0[a] + 1;
          p[a] = static_cast<double>(c0[a]) + 0.5 * static_cast<double>(cells[a]);
          w[a] = 0.5 * static_cast<double>(cells[a]) + kPad;
        }
        double lo[3], hi[3];
        if (!dependentBox(p, w, lo, hi))
        {
          continue; // outside the dependent's domain: no sample of it there
        }
        // The own grid's blocks under the box: all empty, and so is this one.
        long d0[3], d1[3];
        for (int a = 0; a < 3; ++a)
        {
          d0[a] = source.CellIndex(a, lo[a]) / kBlock;
          d1[a] = source.CellIndex(a, hi[a]) / kBlock;
        }
        bool visible = false;
        for (long z = d0[2]; z <= d1[2] && !visible; ++z)
          for (long y = d0[1]; y <= d1[1] && !visible; ++y)
            for (long x = d0[0]; x <= d1[0] && !visible; ++x)
            {
              visible = !own.IsBlockEmpty(x, y, z);
            }
        if (!visible)
        {
          continue;
        }
        const std::size_t block = static_cast<std::size_t>(bx + m_Blocks[0] * (by + m_Blocks[1] * bz));
        // Blocks neighbouring layers may share a word of cell bits: OR them in atomically.
        auto setRow = [&](long y, long z, uint64_t row) {
          const std::size_t at =
            static_cast<std::size_t>(c0[0] + (c0[1] + y) * layout.Stride[1] + (c0[2] + z) * layout.Stride[2]);
          const unsigned int shift = static_cast<unsigned int>(at & 63);
          __atomic_fetch_or(&m_CellVisible[at >> 6], row << shift, __ATOMIC_RELAXED);
          if (shift + static_cast<unsigned int>(cells[0]) > 64)
          {
            __atomic_fetch_or(&m_CellVisible[(at >> 6) + 1], row >> (64 - shift), __ATOMIC_RELAXED);
          }
        };
        // The whole block at once where the voxels under it lie in one zero run (it stays
        // empty) or meet none (every cell would be found visible): most blocks inside the
        // dependent's object, and the cells' tests only along its surface.
        float low, high;
        const bool finite = source.VoxelRange(lo, hi, low, high);
        if (finite && runs.Contain(low, high))
        {
          continue;
        }
        if (!fine || runs.Empty() || (finite && !runs.Meet(low, high)))
        {
          for (long z = 0; z < cells[2]; ++z)
            for (long y = 0; y < cells[1]; ++y)
              setRow(y, z, (uint64_t{ 1 } << cells[0]) - 1);
          m_Empty[block] = 0;
          continue;
        }
        bool anyCell = false;
        for (long z = 0; z < cells[2]; ++z)
          for (long y = 0; y < cells[1]; ++y)
          {
            uint64_t row = 0;
            for (long x = 0; x < cells[0]; ++x)
            {
              const double q[3] = { static_cast<double>(c0[0] + x) + 0.5, static_cast<double>(c0[1] + y) + 0.5,
                                    static_cast<double>(c0[2] + z) + 0.5 };
              double cl[3], ch[3];
              if (dependentBox(q, cellHalf, cl, ch) && MayBeVisible(source, runs, cl, ch))
              {
                row |= uint64_t{ 1 } << x;
              }
            }
            if (row)
            {
              anyCell = true;
              setRow(y, z, row);
            }
          }
        if (anyCell)
        {
          m_Empty[block] = 0;
        }
      }
  };
  itk::MultiThreaderBase::New()->ParallelizeArray(0, static_cast<itk::SizeValueType>(m_Blocks[2]), layer, nullptr);
  ComputeDistances();
  ++m_Version;
}

} // namespace detail
} // namespace depvr
