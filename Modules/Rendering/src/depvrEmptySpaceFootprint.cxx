#include "depvrEmptySpaceFootprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace depvr {
namespace detail {
namespace {
/** Inverse of a 3x3 matrix by cofactors (the index maps are well conditioned: spacing and
 * direction cosines). */
void Invert(const double m[3][3], double inv[3][3])
{
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const int a = (j + 1) % 3, b = (j + 2) % 3, c = (i + 1) % 3, d = (i + 2) % 3;
      inv[i][j] = (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det;
    }
  }
}
} // namespace

void EmptySpaceFootprint::Compute(const EmptySpaceGrid & grid,
                                  const VolumeView & v,
                                  const CameraFrame & frame)
{
  m_Width = frame.Width;
  m_Height = frame.Height;
  m_Depth.assign(static_cast<std::size_t>(m_Width) * m_Height, std::numeric_limits<float>::infinity());
  m_Exit.assign(m_Depth.size(), -std::numeric_limits<float>::infinity());
  double inv[3][3];
  Invert(v.M, inv);
  const long n[3] = { grid.GetNumberOfBlocks(0), grid.GetNumberOfBlocks(1), grid.GetNumberOfBlocks(2) };
  const long k = EmptySpaceGrid::kBlock;
  auto emptyOrOutside = [&](long x, long y, long z) {
    return x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2] || grid.IsBlockEmpty(x, y, z);
  };
  if (m_SurfaceOf != &grid || m_SurfaceVersion != grid.GetVersion()) {
    m_Surface.clear();
    for (long bz = 0; bz < n[2]; ++bz)
      for (long by = 0; by < n[1]; ++by)
        for (long bx = 0; bx < n[0]; ++bx) {
          if (grid.IsBlockEmpty(bx, by, bz)) {
            continue;
          }
          bool surface = false;
          for (long dz = -1; dz <= 1 && !surface; ++dz)
            for (long dy = -1; dy <= 1 && !surface; ++dy)
              for (long dx = -1; dx <= 1 && !surface; ++dx) {
                surface = (dx || dy || dz) && emptyOrOutside(bx + dx, by + dy, bz + dz);
              }
          if (surface) {
            m_Surface.insert(m_Surface.end(), { bx, by, bz });
          }
        }
    m_SurfaceOf = &grid;
    m_SurfaceVersion = grid.GetVersion();
  }
  const double s = frame.PixelSpacing;
  // Screen position (u, v) and depth t of an index point are affine in the index:
  // L[j] . idx + L0[j] with L[j] = axis_j^T M^-1 and L0[j] = axis_j . (-M^-1 O - centre). So a box's
  // extremes over its eight corners are each axis' smaller or larger product, summed.
  const double * axes[3] = { frame.Right.data(), frame.Up.data(), frame.Direction.data() };
  double L[3][3], L0[3];
  for (int j = 0; j < 3; ++j) {
    L0[j] = 0.0;
    for (int a = 0; a < 3; ++a) {
      L[j][a] = axes[j][0] * inv[0][a] + axes[j][1] * inv[1][a] + axes[j][2] * inv[2][a];
    }
    for (int i = 0; i < 3; ++i) {
      const double w = -(inv[i][0] * v.O[0] + inv[i][1] * v.O[1] + inv[i][2] * v.O[2]) - frame.Center[i];
      L0[j] += axes[j][i] * w;
    }
  }
  for (std::size_t q = 0; q < m_Surface.size(); q += 3) {
    const long bx = m_Surface[q], by = m_Surface[q + 1], bz = m_Surface[q + 2];
    // The block's box of voxel positions, and its extent on screen and in depth.
    const long b[3] = { bx, by, bz };
    double lo[3], hi[3];
    // Widened by a millionth of a voxel: samples up to kFaceTolerance outside the domain's faces
    // still lie in its first and last cells, and a rectangle without margin must keep them at
    // any zoom.
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<double>(b[a] * k) - 1e-6;
      hi[a] = static_cast<double>(std::min((b[a] + 1) * k, std::max<long>(v.Size[a] - 1, 0))) + 1e-6;
    }
    double low[3], high[3]; // umin vmin tmin, umax vmax tmax
    for (int j = 0; j < 3; ++j) {
      low[j] = high[j] = L0[j];
      for (int a = 0; a < 3; ++a) {
        const double p = L[j][a] * lo[a], r = L[j][a] * hi[a];
        low[j] += std::min(p, r);
        high[j] += std::max(p, r);
      }
    }
    const double umin = low[0], umax = high[0], vmin = low[1], vmax = high[1], tmin = low[2], tmax = high[2];
    // Pixel (c, r) has its ray at u = (c + 0.5 - W/2) s, v = (H/2 - r - 0.5) s: the pixels whose
    // rays cross the corners' bounding rectangle, up to kPixelTolerance for rounding (the corners'
    // projections are exact to ~1e-12 pixels). A pixel or two of margin on each side more than
    // doubled the rectangles of blocks a few pixels wide, and each pixel too many starts its ray
    // early or traces a ray that meets nothing.
    constexpr double kPixelTolerance = 1e-6;
    const double c0 = std::ceil(umin / s + 0.5 * m_Width - 0.5 - kPixelTolerance);
    const double c1 = std::floor(umax / s + 0.5 * m_Width - 0.5 + kPixelTolerance);
    const double r0 = std::ceil(0.5 * m_Height - 0.5 - vmax / s - kPixelTolerance);
    const double r1 = std::floor(0.5 * m_Height - 0.5 - vmin / s + kPixelTolerance);
    if (c0 > c1 || r0 > r1) {
      continue; // between pixel centres
    }
    if (c1 < 0.0 || r1 < 0.0 || c0 >= m_Width || r0 >= m_Height) {
      continue;
    }
    const long cLo = static_cast<long>(std::max(c0, 0.0));
    const long cHi = static_cast<long>(std::min(c1, static_cast<double>(m_Width - 1)));
    const long rLo = static_cast<long>(std::max(r0, 0.0));
    const long rHi = static_cast<long>(std::min(r1, static_cast<double>(m_Height - 1)));
    // A millimetre-scale margin in depth on top of the sample's: the frame's axes are
    // orthonormal only up to rounding.
    const double exact = tmin - 1e-6 * (1.0 + std::abs(tmin));
    float depth = static_cast<float>(exact);
    if (static_cast<double>(depth) > exact) {
      depth = std::nextafter(depth, -std::numeric_limits<float>::infinity());
    }
    const double exactExit = tmax + 1e-6 * (1.0 + std::abs(tmax));
    float exit = static_cast<float>(exactExit);
    if (static_cast<double>(exit) < exactExit) {
      exit = std::nextafter(exit, std::numeric_limits<float>::infinity());
    }
    for (long r = rLo; r <= rHi; ++r) {
      float * row = m_Depth.data() + static_cast<std::size_t>(r) * m_Width;
      float * rowExit = m_Exit.data() + static_cast<std::size_t>(r) * m_Width;
      for (long c = cLo; c <= cHi; ++c) {
        row[c] = std::min(row[c], depth);
        rowExit[c] = std::max(rowExit[c], exit);
      }
    }
  }
}

} // namespace detail
} // namespace depvr
