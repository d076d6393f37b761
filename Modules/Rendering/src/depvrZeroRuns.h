#ifndef depvrZeroRuns_h
#define depvrZeroRuns_h

// Private to the renderer (Modules/Rendering/src): the value intervals that a classification
// table maps to opacity 0, as the block grids test them (EmptySpaceGrid's Classify and MapFrom).

#include "depvrClassificationTable.h"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace depvr
{
namespace detail
{
// A sample interpolated from voxels in [low, high] lies in [low - m, high + m]: m covers float
// rounding and the extrapolation by up to kFaceTolerance on the domain's faces, both far below
// 1e-5 of the largest magnitude among the voxels (not of each end: near 0 the spread counts).
inline void
Widen(float low, float high, float & wideLow, float & wideHigh)
{
  const float m = 1e-5f * std::max({ std::abs(low), std::abs(high), 1e-30f });
  wideLow = low - m;
  wideHigh = high + m;
}

// The table entries such a sample reads run from LowKey(wideLow) to HighKey(wideHigh); both keys
// are non-decreasing in the value.
inline long
LowKey(const ClassificationTable & table, float value)
{
  return static_cast<long>(std::floor(table.Position(value)));
}

inline long
HighKey(const ClassificationTable & table, float value)
{
  return static_cast<long>(std::ceil(table.Position(value)));
}

// Floats in the order of their values as unsigned integers (for bisection over floats).
inline uint32_t
OrderedKey(float x)
{
  uint32_t u;
  std::memcpy(&u, &x, sizeof u);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

inline float
FromOrderedKey(uint32_t k)
{
  const uint32_t u = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
  float x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

/** The value interval [Low, High] of one run of zero-opacity entries [r0, r1]: a sample
 * interpolated from finite voxels in [lo, hi], widened to [wlo, whi], reads entries of that run
 * alone exactly when wlo >= Low and whi <= High. Found by bisection on the very keys the block
 * test uses, so cells and blocks agree. */
struct ZeroRun
{
  float Low;
  float High;
};

inline bool
MakeZeroRun(const ClassificationTable & table, long r0, long r1, ZeroRun & run)
{
  const uint32_t first = OrderedKey(-std::numeric_limits<float>::max());
  const uint32_t last = OrderedKey(std::numeric_limits<float>::max());
  // Smallest value whose low key is >= r0.
  if (LowKey(table, FromOrderedKey(last)) < r0)
  {
    return false;
  }
  uint32_t a = first, b = last;
  while (a < b)
  {
    const uint32_t m = a + (b - a) / 2;
    if (LowKey(table, FromOrderedKey(m)) >= r0)
    {
      b = m;
    }
    else
    {
      a = m + 1;
    }
  }
  run.Low = FromOrderedKey(a);
  // Largest value whose high key is <= r1.
  if (HighKey(table, FromOrderedKey(first)) > r1)
  {
    return false;
  }
  a = first;
  b = last;
  while (a < b)
  {
    const uint32_t m = a + (b - a + 1) / 2;
    if (HighKey(table, FromOrderedKey(m)) <= r1)
    {
      a = m;
    }
    else
    {
      b = m - 1;
    }
  }
  run.High = FromOrderedKey(a);
  return run.Low <= run.High;
}

/** The runs of zero-opacity entries of a table (opaque[i]: whether entry i is), as value
 * intervals; beyond kMaxRuns of them the values of the others count as visible (only a cost,
 * never a changed picture). */
class ZeroRuns
{
public:
  static constexpr std::size_t kMaxRuns = 16;

  ZeroRuns(const ClassificationTable & table, const std::vector<uint8_t> & opaque)
  {
    const long n = static_cast<long>(opaque.size());
    for (long i = 0; i < n && m_Count < kMaxRuns;)
    {
      if (opaque[i])
      {
        ++i;
        continue;
      }
      long j = i;
      while (j + 1 < n && !opaque[j + 1])
      {
        ++j;
      }
      if (MakeZeroRun(table, i, j, m_Runs[m_Count]))
      {
        ++m_Count;
      }
      i = j + 1;
    }
  }

  /** Whether every sample interpolated from finite voxels in [lo, hi] has opacity 0 (Widen). */
  bool
  Contain(float lo, float hi) const
  {
    float low, high;
    Widen(lo, hi, low, high);
    return ContainWidened(low, high);
  }

  /** Whether [low, high], already widened by the caller, lies in one run. */
  bool
  ContainWidened(float low, float high) const
  {
    for (std::size_t r = 0; r < m_Count; ++r)
    {
      if (low >= m_Runs[r].Low && high <= m_Runs[r].High)
      {
        return true;
      }
    }
    return false;
  }

  /** Whether [lo, hi] meets a run: where it does not, every value in it is visible. */
  bool
  Meet(float lo, float hi) const
  {
    for (std::size_t r = 0; r < m_Count; ++r)
    {
      if (lo <= m_Runs[r].High && hi >= m_Runs[r].Low)
      {
        return true;
      }
    }
    return false;
  }

  /** Whether there is a run at all. */
  bool
  Empty() const
  {
    return m_Count == 0;
  }

private:
  ZeroRun m_Runs[kMaxRuns];
  std::size_t m_Count{ 0 };
};

} // namespace detail
} // namespace depvr

#endif
