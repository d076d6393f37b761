#ifndef depvrBenchHelpers_h
#define depvrBenchHelpers_h

// Private to Applications/depvr: what the bench's turntable (depvrBench.cxx) and its accuracy
// tables (depvrBenchAccuracy.cxx) share.
#include "depvrBench.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "nlohmann/json.hpp"
#include <algorithm>
#include <chrono>
#include <vector>

namespace depvr
{
namespace bench
{
using Clock = std::chrono::steady_clock;
using Json = nlohmann::json;

/** Milliseconds since t. */
inline double
Since(Clock::time_point t)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/** The median (0 for none). */
inline double
Median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/** The reference transfer function as VTK's comparison needs it: piecewise linear. */
inline const PiecewiseLinearTransferFunction &
PiecewiseForVTK(const TransferFunction * f)
{
  const auto * piecewise = dynamic_cast<const PiecewiseLinearTransferFunction *>(f);
  if (!piecewise)
    throw UserError("--vtk", "VTK's comparison needs a piecewise-linear reference transfer function");
  return *piecewise;
}

/** The time-vs-error table and the tolerance rows of `bench --accuracy` (depvrBenchAccuracy.cxx). */
Json
RunAccuracy(BenchContext & c, const BenchOptions & options);
} // namespace bench
} // namespace depvr

#endif
