#include "depvrEmptySpaceGrid.h"
#include "depvrZeroRuns.h"

#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace depvr
{
namespace detail
{

void
EmptySpaceGrid::Build(const VolumeView & v)
{
  for (int a = 0; a < 3; ++a)
  {
    const long cells = std::max<long>(1, v.Size[a] - 1);
    m_Blocks[a] = (cells + kBlock - 1) / kBlock;
    m_BlocksU[a] = static_cast<unsigned long>(m_Blocks[a]);
  }
  const std::size_t count = static_cast<std::size_t>(m_Blocks[0] * m_Blocks[1] * m_Blocks[2]);
  m_Min.assign(count, std::numeric_limits<float>::infinity());
  m_Max.assign(count, -std::numeric_limits<float>::infinity());
  m_HasNaN.assign(count, 0);
  m_Empty.assign(count, 0);
  m_EmptyFraction = 0.0;
  m_Classified = false;
  ++m_Version;
  // A block of cells [b * kBlock, (b + 1) * kBlock) reads voxels b * kBlock .. (b + 1) * kBlock
  // (the far corners of its last cells), clamped to the volume: blocks share their faces.
  auto range = [&](int a, long b, long & lo, long & hi) {
    lo = b * kBlock;
    hi = std::min((b + 1) * kBlock, v.Size[a] - 1);
  };
  // Layers of blocks in parallel: each writes its own blocks.
  auto layer = [&](itk::SizeValueType layerIndex) {
    const long bz = static_cast<long>(layerIndex);
    for (long by = 0; by < m_Blocks[1]; ++by)
      for (long bx = 0; bx < m_Blocks[0]; ++bx)
      {
        long x0, x1, y0, y1, z0, z1;
        range(0, bx, x0, x1);
        range(1, by, y0, y1);
        range(2, bz, z0, z1);
        float lo = std::numeric_limits<float>::infinity();
        float hi = -lo;
        bool nan = false;
        for (long z = z0; z <= z1; ++z)
          for (long y = y0; y <= y1; ++y)
          {
            const float * row = v.Data + y * v.Stride[1] + z * v.Stride[2];
            for (long x = x0; x <= x1; ++x)
            {
              const float value = row[x];
              nan |= value != value;
              lo = value < lo ? value : lo;
              hi = value > hi ? value : hi;
            }
          }
        const std::size_t b = static_cast<std::size_t>(bx + m_Blocks[0] * (by + m_Blocks[1] * bz));
        m_Min[b] = lo;
        m_Max[b] = hi;
        m_HasNaN[b] = nan ? 1 : 0;
      }
  };
  itk::MultiThreaderBase::New()->ParallelizeArray(0, static_cast<itk::SizeValueType>(m_Blocks[2]), layer, nullptr);
}

void
EmptySpaceGrid::Classify(const ClassificationTable & table, const VolumeView & volume)
{
  // Emptiness depends on where the table's step opacity is zero, nothing else: a turntable
  // with one transfer function classifies (and computes distances) once.
  const std::size_t n = table.GetNumberOfEntries();
  std::vector<uint8_t> opaque(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    unsigned int index;
    float fraction;
    opaque[i] = table.AlphaStepAt(static_cast<float>(i), index, fraction) > 0.0f ? 1 : 0;
  }
  if (m_Classified && opaque == m_ClassifiedOpaque && table.GetLower() == m_ClassifiedLower &&
      table.GetUpper() == m_ClassifiedUpper)
  {
    return;
  }
  m_Classified = true;
  ++m_Version;
  m_ClassifiedOpaque = opaque;
  m_ClassifiedLower = table.GetLower();
  m_ClassifiedUpper = table.GetUpper();
  // prefix[i] = number of table entries below i with non-zero step opacity.
  std::vector<uint32_t> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    prefix[i + 1] = prefix[i] + opaque[i];
  }
  auto anyOpaque = [&](long lo, long hi) {
    lo = std::max<long>(lo, 0);
    hi = std::min<long>(hi, static_cast<long>(n) - 1);
    return hi >= lo && prefix[hi + 1] - prefix[lo] > 0;
  };
  for (std::size_t b = 0; b < m_Empty.size(); ++b)
  {
    bool opaque = false;
    if (m_HasNaN[b])
    {
      // A sample that reads a NaN voxel classifies as position 0.
      opaque = anyOpaque(0, 1);
    }
    if (!opaque && m_Min[b] <= m_Max[b])
    {
      float low, high;
      Widen(m_Min[b], m_Max[b], low, high);
      opaque = anyOpaque(LowKey(table, low), HighKey(table, high));
    }
    m_Empty[b] = opaque ? 0 : 1;
  }
  ClassifyCells(table, volume, opaque);
  ComputeDistances();
}

void
EmptySpaceGrid::Combine(const EmptySpaceGrid & a, const EmptySpaceGrid & b)
{
  if (m_CombinedFrom[0] == &a && m_CombinedFrom[1] == &b && m_CombinedVersions[0] == a.m_Version &&
      m_CombinedVersions[1] == b.m_Version && m_Empty.size() == a.m_Empty.size())
  {
    return;
  }
  for (int i = 0; i < 3; ++i)
  {
    m_Blocks[i] = a.m_Blocks[i];
    m_BlocksU[i] = a.m_BlocksU[i];
  }
  m_Min.clear();
  m_Max.clear();
  m_HasNaN.clear();
  m_CellVisible.clear(); // only the leaps use a pair grid
  m_AnyTransparentCell = false;
  m_Empty.resize(a.m_Empty.size());
  for (std::size_t i = 0; i < m_Empty.size(); ++i)
  {
    m_Empty[i] = a.m_Empty[i] != 0 && b.m_Empty[i] != 0 ? 1 : 0;
  }
  ComputeDistances();
  m_Classified = false;
  ++m_Version;
  m_CombinedFrom[0] = &a;
  m_CombinedFrom[1] = &b;
  m_CombinedVersions[0] = a.m_Version;
  m_CombinedVersions[1] = b.m_Version;
}

void
EmptySpaceGrid::ClassifyCells(const ClassificationTable & table, const VolumeView & volume,
                              const std::vector<uint8_t> & opaque)
{
  const ZeroRuns runs(table, opaque);
  auto transparent = [&](float lo, float hi) { return runs.Contain(lo, hi); };

  const VolumeView & v = volume;
  const std::size_t voxels = static_cast<std::size_t>(v.Size[0] * v.Size[1] * v.Size[2]);
  m_CellVisible.assign((voxels + 63) / 64, 0);
  auto mark = [&](long base) {
    const std::size_t at = static_cast<std::size_t>(base);
    m_CellVisible[at >> 6] |= uint64_t{ 1 } << (at & 63);
  };
  constexpr long K = kBlock;
  // One thread: in parallel it gained 8% (the pass is bound by memory), not worth the care
  // that blocks of neighbouring layers share 64-bit words.
  bool anyTransparent = false;
  for (long bz = 0; bz < m_Blocks[2]; ++bz)
    for (long by = 0; by < m_Blocks[1]; ++by)
      for (long bx = 0; bx < m_Blocks[0]; ++bx)
      {
        const std::size_t block = static_cast<std::size_t>(bx + m_Blocks[0] * (by + m_Blocks[1] * bz));
        if (m_Empty[block])
        {
          continue; // every cell of it is transparent: the bits stay 0
        }
        const long c0[3] = { bx * K, by * K, bz * K };
        long cells[3];
        for (int a = 0; a < 3; ++a)
        {
          cells[a] = std::min(c0[a] + K - 1, v.Hi[a]) - c0[a] + 1;
        }
        const bool finite = !m_HasNaN[block] && std::isfinite(m_Min[block]) && std::isfinite(m_Max[block]);
        if (!finite)
        {
          // Cells that read a NaN or an infinite voxel stay visible; the others by their corners.
          for (long z = 0; z < cells[2]; ++z)
            for (long y = 0; y < cells[1]; ++y)
              for (long x = 0; x < cells[0]; ++x)
              {
                const long base = (c0[0] + x) * v.Stride[0] + (c0[1] + y) * v.Stride[1] + (c0[2] + z) * v.Stride[2];
                float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                bool allFinite = true;
                for (int q = 0; q < 8; ++q)
                {
                  const float value = v.Data[base + ((q & 1) ? v.Next[0] : 0) + ((q & 2) ? v.Next[1] : 0) +
                                             ((q & 4) ? v.Next[2] : 0)];
                  allFinite = allFinite && std::isfinite(value);
                  lo = std::min(lo, value);
                  hi = std::max(hi, value);
                }
                if (!allFinite || !transparent(lo, hi))
                {
                  mark(base);
                }
                else
                {
                  anyTransparent = true;
                }
              }
          continue;
        }
        // Min and max over each cell's corners, separably: along x, then y, then z.
        float mn[K + 1][K + 1][K], mx[K + 1][K + 1][K];
        for (long z = 0; z <= cells[2]; ++z)
          for (long y = 0; y <= cells[1]; ++y)
          {
            const long zz = c0[2] + (v.Next[2] ? z : 0);
            const long yy = c0[1] + (v.Next[1] ? y : 0);
            const float * row = v.Data + yy * v.Stride[1] + zz * v.Stride[2] + c0[0];
            for (long x = 0; x < cells[0]; ++x)
            {
              const float p = row[x], q = row[x + (v.Next[0] ? 1 : 0)];
              mn[z][y][x] = std::min(p, q);
              mx[z][y][x] = std::max(p, q);
            }
          }
        for (long z = 0; z <= cells[2]; ++z)
          for (long y = 0; y < cells[1]; ++y)
            for (long x = 0; x < cells[0]; ++x)
            {
              mn[z][y][x] = std::min(mn[z][y][x], mn[z][y + 1][x]);
              mx[z][y][x] = std::max(mx[z][y][x], mx[z][y + 1][x]);
            }
        for (long z = 0; z < cells[2]; ++z)
          for (long y = 0; y < cells[1]; ++y)
          {
            // The row's cells are consecutive bits: set them in one or two words.
            uint64_t row = 0;
            for (long x = 0; x < cells[0]; ++x)
            {
              const float lo = std::min(mn[z][y][x], mn[z + 1][y][x]);
              const float hi = std::max(mx[z][y][x], mx[z + 1][y][x]);
              row |= transparent(lo, hi) ? 0u : uint64_t{ 1 } << x;
            }
            anyTransparent = anyTransparent || row != (uint64_t{ 1 } << cells[0]) - 1;
            if (row)
            {
              const std::size_t at = static_cast<std::size_t>(c0[0] + (c0[1] + y) * v.Stride[1] + (c0[2] + z) * v.Stride[2]);
              const unsigned int shift = static_cast<unsigned int>(at & 63);
              m_CellVisible[at >> 6] |= row << shift;
              if (shift + static_cast<unsigned int>(cells[0]) > 64)
              {
                m_CellVisible[(at >> 6) + 1] |= row >> (64 - shift);
              }
            }
          }
      }
  m_AnyTransparentCell = anyTransparent;
}

void
EmptySpaceGrid::ComputeDistances()
{
  // Two-pass chamfer with all 26 neighbours at weight 1: exact for the chessboard metric.
  // Blocks outside the grid count as empty: rays leave the domain there anyway.
  const long nx = m_Blocks[0], ny = m_Blocks[1], nz = m_Blocks[2];
  std::vector<unsigned int> d(m_Empty.size());
  const unsigned int far = kMaxDistance;
  for (std::size_t b = 0; b < d.size(); ++b)
  {
    d[b] = m_Empty[b] ? far : 0;
  }
  auto at = [&](long x, long y, long z) { return static_cast<std::size_t>(x + nx * (y + ny * z)); };
  auto pass = [&](int sign) {
    const long x0 = sign > 0 ? 0 : nx - 1, y0 = sign > 0 ? 0 : ny - 1, z0 = sign > 0 ? 0 : nz - 1;
    for (long iz = 0, z = z0; iz < nz; ++iz, z += sign)
      for (long iy = 0, y = y0; iy < ny; ++iy, y += sign)
        for (long ix = 0, x = x0; ix < nx; ++ix, x += sign)
        {
          unsigned int & here = d[at(x, y, z)];
          if (here == 0)
          {
            continue;
          }
          // The 13 neighbours visited before this block in this pass' raster order.
          for (long dz = -1; dz <= 0; ++dz)
            for (long dy = -1; dy <= 1; ++dy)
              for (long dx = -1; dx <= 1; ++dx)
              {
                if (dz == 0 && (dy > 0 || (dy == 0 && dx >= 0)))
                {
                  continue;
                }
                const long qx = x + sign * dx, qy = y + sign * dy, qz = z + sign * dz;
                if (qx < 0 || qy < 0 || qz < 0 || qx >= nx || qy >= ny || qz >= nz)
                {
                  continue;
                }
                here = std::min(here, d[at(qx, qy, qz)] + 1);
              }
        }
  };
  pass(1);
  pass(-1);
  std::size_t empty = 0;
  for (std::size_t b = 0; b < d.size(); ++b)
  {
    m_Empty[b] = static_cast<uint8_t>(std::min(d[b], far));
    empty += d[b] != 0 ? 1 : 0;
  }
  m_EmptyFraction = d.empty() ? 0.0 : static_cast<double>(empty) / static_cast<double>(d.size());
}


} // namespace detail
} // namespace depvr
