#include "depvrEmptySpaceGrid.h"

#include <algorithm>
#include <cmath>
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
  }
  const std::size_t count = static_cast<std::size_t>(m_Blocks[0] * m_Blocks[1] * m_Blocks[2]);
  m_Min.assign(count, std::numeric_limits<float>::infinity());
  m_Max.assign(count, -std::numeric_limits<float>::infinity());
  m_HasNaN.assign(count, 0);
  m_Empty.assign(count, 0);
  // Each voxel belongs to the blocks of every cell it is a corner of: along an axis, voxel i is
  // a corner of cells i - 1 and i, which may lie in two blocks.
  for (long z = 0; z < v.Size[2]; ++z)
  {
    const long bz0 = std::min(std::max<long>(z - 1, 0) / kBlock, m_Blocks[2] - 1);
    const long bz1 = std::min(z / kBlock, m_Blocks[2] - 1);
    for (long y = 0; y < v.Size[1]; ++y)
    {
      const long by0 = std::min(std::max<long>(y - 1, 0) / kBlock, m_Blocks[1] - 1);
      const long by1 = std::min(y / kBlock, m_Blocks[1] - 1);
      const float * row = v.Data + y * v.Stride[1] + z * v.Stride[2];
      for (long x = 0; x < v.Size[0]; ++x)
      {
        const long bx0 = std::min(std::max<long>(x - 1, 0) / kBlock, m_Blocks[0] - 1);
        const long bx1 = std::min(x / kBlock, m_Blocks[0] - 1);
        const float value = row[x];
        for (long bz = bz0; bz <= bz1; ++bz)
          for (long by = by0; by <= by1; ++by)
            for (long bx = bx0; bx <= bx1; ++bx)
            {
              const std::size_t b = static_cast<std::size_t>(bx + m_Blocks[0] * (by + m_Blocks[1] * bz));
              if (std::isnan(value))
              {
                m_HasNaN[b] = 1;
              }
              else
              {
                m_Min[b] = std::min(m_Min[b], value);
                m_Max[b] = std::max(m_Max[b], value);
              }
            }
      }
    }
  }
}

void
EmptySpaceGrid::Classify(const ClassificationTable & table)
{
  // prefix[i] = number of table entries below i with non-zero step opacity.
  const std::size_t n = table.GetNumberOfEntries();
  std::vector<uint32_t> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    unsigned int index;
    float fraction;
    const float alpha = table.AlphaStepAt(static_cast<float>(i), index, fraction);
    prefix[i + 1] = prefix[i] + (alpha > 0.0f ? 1u : 0u);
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
      // A sample interpolated from these voxels reads the entries from floor(position(min)) to
      // ceil(position(max)); a relative margin far above float rounding widens the range.
      const float lowValue = m_Min[b] - 1e-5f * std::max(std::abs(m_Min[b]), 1e-30f);
      const float highValue = m_Max[b] + 1e-5f * std::max(std::abs(m_Max[b]), 1e-30f);
      const long lo = static_cast<long>(std::floor(table.Position(lowValue)));
      const long hi = static_cast<long>(std::ceil(table.Position(highValue)));
      opaque = anyOpaque(lo, hi);
    }
    m_Empty[b] = opaque ? 0 : 1;
  }
}

double
EmptySpaceGrid::EmptyFraction() const
{
  if (m_Empty.empty())
  {
    return 0.0;
  }
  std::size_t empty = 0;
  for (uint8_t e : m_Empty)
  {
    empty += e;
  }
  return static_cast<double>(empty) / static_cast<double>(m_Empty.size());
}

} // namespace detail
} // namespace depvr
