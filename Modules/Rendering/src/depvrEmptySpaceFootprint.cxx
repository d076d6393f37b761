#include "depvrEmptySpaceFootprint.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <system_error>
#include <thread>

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

bool EmptySpaceFootprint::UpdateSurfaceCells(const VolumeView & v,
                                             const EmptySpaceGrid & cells,
                                             const EmptySpaceGrid * moreCells,
                                             bool parallel)
{
  const unsigned long versions[2] = { cells.GetVersion(), moreCells ? moreCells->GetVersion() : 0 };
  const bool same = m_CellsOf[0] == &cells && m_CellsOf[1] == moreCells && m_CellsVersion[0] == versions[0] &&
                    m_CellsVersion[1] == versions[1];
  if (same && m_CellsBuilt) {
    return m_CellsUsable;
  }
  m_SurfaceCells.clear();
  m_SurfaceCells.shrink_to_fit();
  m_CellsBuilt = false;
  m_CellsUsable = false;
  if (!same) {
    // The first frame of a classification keeps the blocks' depths: finding the surface cells
    // costs about as much as a frame's rays save, so a single picture would only pay for it.
    m_CellsOf[0] = &cells;
    m_CellsOf[1] = moreCells;
    m_CellsVersion[0] = versions[0];
    m_CellsVersion[1] = versions[1];
    return false;
  }
  m_CellsBuilt = true;
  // The bits of a cell's 26 neighbours are the visible bits shifted by fixed offsets when the
  // volume is stored x fastest without gaps, and every axis has a voxel after its last cell:
  // those voxels (x = Size - 1, ...) start no cell, so their bits are clear and stand for the
  // outside, also where an offset wraps into the next row.
  const long sx = v.Size[0], sy = v.Size[1], sz = v.Size[2];
  m_CellsUsable = sx >= 2 && sy >= 2 && sz >= 2 && v.Stride[0] == 1 && v.Stride[1] == sx && v.Stride[2] == sx * sy &&
                  sx <= 65536 && sy <= 65536 && sz <= 65536; // cells stored as 16-bit indices
  const long words = static_cast<long>((static_cast<std::size_t>(sx * sy * sz) + 63) / 64);
  m_CellsUsable = m_CellsUsable && cells.GetNumberOfCellFlagWords() == static_cast<std::size_t>(words) &&
                  (!moreCells || moreCells->GetNumberOfCellFlagWords() == static_cast<std::size_t>(words));
  if (!m_CellsUsable) {
    return false;
  }
  const uint64_t * a = cells.GetCellFlags();
  const uint64_t * b = moreCells ? moreCells->GetCellFlags() : nullptr;
  // Zero words before and after, wider than a plane of offsets, so bitsFrom needs no bounds.
  const long pad = (sx * sy + sx + 1) / 64 + 2;
  std::vector<uint64_t> visible(static_cast<std::size_t>(words + 2 * pad), 0);
  for (long w = 0; w < words; ++w) {
    visible[pad + w] = a[w] | (b ? b[w] : 0);
  }
  const uint64_t * bits = visible.data() + pad;
  auto bitsFrom = [bits](long start) -> uint64_t { // the 64 bits from bit `start` on; 0 outside
    const long q = start >> 6; // floor, also below 0
    const unsigned r = static_cast<unsigned>(start & 63);
    // (hi << 1) << (63 - r): hi << (64 - r) without the undefined shift by 64 when r is 0.
    return (bits[q] >> r) | ((bits[q + 1] << 1) << (63 - r));
  };
  // Neighbour (dx, dy, dz) is bit NeighbourBit(dx, dy, dz) of a cell's mask (13, itself, unused).
  long offsets[27];
  for (long dz = -1; dz <= 1; ++dz)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        offsets[NeighbourBit(dx, dy, dz)] = dx + sx * (dy + sy * dz);
      }
  // A noisy volume can make most visible cells surface cells: past one per 16 voxels (three
  // quarters of a byte per voxel; a brain MRI has one per 50) the blocks' depths are used
  // instead, as the list would cost more memory and more splatting per frame than it saves.
  const std::size_t cap = static_cast<std::size_t>(sx * sy * sz) / 16;
  // Row by row, 64 cells at a time, so a cell's x, y and z need no division; the slabs of z
  // below and above `middle` on two threads when there are two.
  auto search = [&](long z0, long z1, std::vector<SurfaceCell> & out) {
    for (long z = z0; z < z1; ++z)
      for (long y = 0; y + 1 < sy; ++y)
        for (long x0 = 0; x0 + 1 < sx; x0 += 64) {
          const long start = x0 + sx * (y + sy * z);
          const long n = std::min<long>(64, sx - 1 - x0); // the row's cells in this chunk
          const uint64_t own = bitsFrom(start) & (n == 64 ? ~uint64_t{ 0 } : (uint64_t{ 1 } << n) - 1);
          if (!own) {
            continue;
          }
          if (out.size() > cap) {
            return; // too many: the caller gives up
          }
          uint64_t hidden[27]; // per neighbour offset: which of the 64 cells see it invisible
          uint64_t any = 0;
          for (int o = 0; o < 27; ++o) {
            hidden[o] = o == 13 ? 0 : ~bitsFrom(start + offsets[o]);
            any |= hidden[o];
          }
          for (uint64_t surface = own & any; surface; surface &= surface - 1) {
            const int bit = __builtin_ctzll(surface);
            uint32_t mask = 0;
            for (int o = 0; o < 27; ++o) {
              mask |= static_cast<uint32_t>((hidden[o] >> bit) & 1u) << o;
            }
            out.push_back({ static_cast<uint16_t>(x0 + bit), static_cast<uint16_t>(y), static_cast<uint16_t>(z), mask });
          }
        }
  };
  const long middle = parallel ? (sz - 1) / 2 : sz - 1;
  std::vector<SurfaceCell> upper;
  std::thread upperThread;
  if (middle < sz - 1) {
    try {
      upperThread = std::thread(search, middle, sz - 1, std::ref(upper));
    } catch (const std::system_error &) {
      // No thread to be had: the upper slab after the lower one.
    }
  }
  search(0, middle, m_SurfaceCells);
  if (upperThread.joinable()) {
    upperThread.join();
  } else {
    search(middle, sz - 1, upper);
  }
  if (m_SurfaceCells.size() + upper.size() > cap) {
    m_SurfaceCells.clear();
    m_SurfaceCells.shrink_to_fit();
    m_CellsUsable = false;
    return false;
  }
  m_SurfaceCells.insert(m_SurfaceCells.end(), upper.begin(), upper.end());
  m_SurfaceCells.shrink_to_fit();
  return true;
}

void EmptySpaceFootprint::Compute(const EmptySpaceGrid & grid,
                                  const VolumeView & v,
                                  const CameraFrame & frame,
                                  const EmptySpaceGrid * cells,
                                  const EmptySpaceGrid * moreCells,
                                  bool parallel)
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
          uint32_t hidden = 0;
          for (long dz = -1; dz <= 1; ++dz)
            for (long dy = -1; dy <= 1; ++dy)
              for (long dx = -1; dx <= 1; ++dx) {
                const bool h = (dx || dy || dz) && emptyOrOutside(bx + dx, by + dy, bz + dz);
                hidden |= h ? uint32_t{ 1 } << NeighbourBit(dx, dy, dz) : 0u;
              }
          if (hidden) {
            m_Surface.push_back({ bx, by, bz, hidden });
          }
        }
    m_SurfaceOf = &grid;
    m_SurfaceVersion = grid.GetVersion();
  }
  const bool byCells = cells && UpdateSurfaceCells(v, *cells, moreCells, parallel);
  // A ray's blocks (and cells) follow each other by steps of 0 or sign(d_a) along each index
  // axis a (d: the rays' index direction), also for a ray moved sideways by the rounding of its
  // samples. So the first visible one on a ray has an invisible (or missing) neighbour among the
  // steps back, and the last one among the steps ahead: only those can start or end a ray in
  // this view, about half of the surface each.
  uint32_t behind = 0, ahead = 0;
  {
    int sign[3];
    for (int a = 0; a < 3; ++a) {
      const double d =
        v.M[a][0] * frame.Direction[0] + v.M[a][1] * frame.Direction[1] + v.M[a][2] * frame.Direction[2];
      sign[a] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
    }
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const long o[3] = { dx, dy, dz };
          bool back = dx || dy || dz, forth = back;
          for (int a = 0; a < 3; ++a) {
            back = back && (o[a] == 0 || o[a] == -sign[a]);
            forth = forth && (o[a] == 0 || o[a] == sign[a]);
          }
          behind |= back ? uint32_t{ 1 } << NeighbourBit(dx, dy, dz) : 0u;
          ahead |= forth ? uint32_t{ 1 } << NeighbourBit(dx, dy, dz) : 0u;
        }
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
  auto splatBlocks = [&]() {
  for (const SurfaceBlock & block : m_Surface) {
    // Its depth (without cells: they give the depths otherwise) and its exit, where it can
    // start or end a ray.
    const bool starts = !byCells && (block.Hidden & behind);
    const bool ends = (block.Hidden & ahead) != 0;
    if (!starts && !ends) {
      continue;
    }
    // The block's box of voxel positions, and its extent on screen and in depth.
    const long b[3] = { block.X, block.Y, block.Z };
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
    float depth = std::numeric_limits<float>::infinity();
    if (starts) {
      const double exact = tmin - 1e-6 * (1.0 + std::abs(tmin));
      depth = static_cast<float>(exact);
      if (static_cast<double>(depth) > exact) {
        depth = std::nextafter(depth, -std::numeric_limits<float>::infinity());
      }
    }
    const double exactExit = tmax + 1e-6 * (1.0 + std::abs(tmax));
    float exit = static_cast<float>(exactExit);
    if (static_cast<double>(exit) < exactExit) {
      exit = std::nextafter(exit, std::numeric_limits<float>::infinity());
    }
    for (long r = rLo; r <= rHi; ++r) {
      if (ends) {
        float * rowExit = m_Exit.data() + static_cast<std::size_t>(r) * m_Width;
        for (long c = cLo; c <= cHi; ++c) {
          rowExit[c] = std::max(rowExit[c], exit);
        }
      }
      if (starts) {
        float * row = m_Depth.data() + static_cast<std::size_t>(r) * m_Width;
        for (long c = cLo; c <= cHi; ++c) {
          row[c] = std::min(row[c], depth);
        }
      }
    }
  }
  };
  // The cells' splat (below) takes the list in chunks from `nextChunk`, into `depths`.
  constexpr std::size_t kChunk = 256;
  std::atomic<std::size_t> nextChunk{ 0 };
  auto splatCells = [&](std::vector<float> & depths) {
  // The depths from the surface cells: the same splat with unit boxes, in pixel units, whose
  // extremes are the corner's products plus fixed per-axis parts. A cell covers a few pixels,
  // so its rectangle is found with integer truncation rather than floor and ceil.
  const double inverse = 1.0 / s;
  double P[3][3], P0[3], low[3], high[3];
  for (int a = 0; a < 3; ++a) {
    P[0][a] = L[0][a] * inverse;  // column
    P[1][a] = -L[1][a] * inverse; // row
    P[2][a] = L[2][a];            // depth
  }
  P0[0] = L0[0] * inverse + 0.5 * m_Width - 0.5;
  P0[1] = 0.5 * m_Height - 0.5 - L0[1] * inverse;
  P0[2] = L0[2];
  for (int j = 0; j < 3; ++j) {
    low[j] = high[j] = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double p = P[j][a] * -1e-6, q = P[j][a] * (1.0 + 1e-6);
      low[j] += std::min(p, q);
      high[j] += std::max(p, q);
    }
  }
  // Up to kPixelTolerance for rounding, as the blocks' rectangles.
  constexpr double kPixelTolerance = 1e-6;
  low[0] -= kPixelTolerance;
  low[1] -= kPixelTolerance;
  high[0] += kPixelTolerance;
  high[1] += kPixelTolerance;
  // Only the cells that can start a ray in this view (`behind`, as for the blocks).
  const double width = static_cast<double>(m_Width), height = static_cast<double>(m_Height);
  const std::size_t count = m_SurfaceCells.size();
  for (std::size_t first = nextChunk.fetch_add(kChunk); first < count; first = nextChunk.fetch_add(kChunk)) {
  for (std::size_t q = first; q < std::min(first + kChunk, count); ++q) {
    const SurfaceCell & cell = m_SurfaceCells[q];
    if (!(cell.Hidden & behind)) {
      continue;
    }
    const double x = cell.X, y = cell.Y, z = cell.Z;
    const double col = P0[0] + P[0][0] * x + P[0][1] * y + P[0][2] * z;
    const double row = P0[1] + P[1][0] * x + P[1][1] * y + P[1][2] * z;
    const double c0 = col + low[0], c1 = col + high[0], r0 = row + low[1], r1 = row + high[1];
    // Pixels c with c0 <= c <= c1 (and rows alike), inside the picture.
    if (!(c1 >= 0.0 && r1 >= 0.0 && c0 <= width - 1.0 && r0 <= height - 1.0)) {
      continue;
    }
    // Truncation is floor for the non-negative values here; c0 + 1 > 0 after the test above
    // only when c0 > -1, so clamp first.
    const long cLo = c0 <= 0.0 ? 0 : static_cast<long>(c0) + (static_cast<double>(static_cast<long>(c0)) < c0 ? 1 : 0);
    const long rLo = r0 <= 0.0 ? 0 : static_cast<long>(r0) + (static_cast<double>(static_cast<long>(r0)) < r0 ? 1 : 0);
    const long cHi = c1 >= width - 1.0 ? static_cast<long>(m_Width) - 1 : static_cast<long>(c1);
    const long rHi = r1 >= height - 1.0 ? static_cast<long>(m_Height) - 1 : static_cast<long>(r1);
    if (cLo > cHi || rLo > rHi) {
      continue; // between pixel centres
    }
    const double tmin = P0[2] + P[2][0] * x + P[2][1] * y + P[2][2] * z + low[2];
    // Twice the blocks' margin: the float's rounding (6e-8 relative) then keeps more than theirs.
    const float depth = static_cast<float>(tmin - 2e-6 * (1.0 + std::abs(tmin)));
    for (long r = rLo; r <= rHi; ++r) {
      float * pixels = depths.data() + static_cast<std::size_t>(r) * m_Width;
      for (long c = cLo; c <= cHi; ++c) {
        pixels[c] = std::min(pixels[c], depth);
      }
    }
  }
  }
  };
  // The blocks write only the exits and the cells only the depths: with threads to spare, the
  // cells' splat runs beside the blocks' (single-threaded set-up was a twentieth of a preview
  // frame), and the calling thread joins it when the blocks are done, into depths of its own
  // that are merged after (the split by chunks balances views and sizes alike).
  if (byCells && parallel) {
    // Allocated before the thread starts: a throw while it runs would end the process.
    m_MoreDepth.assign(m_Depth.size(), std::numeric_limits<float>::infinity());
    std::thread cellsThread;
    try {
      cellsThread = std::thread(splatCells, std::ref(m_Depth));
    } catch (const std::system_error &) {
      // No thread to be had: the same splats, one after the other.
    }
    splatBlocks();
    if (cellsThread.joinable()) {
      splatCells(m_MoreDepth);
      cellsThread.join();
      for (std::size_t i = 0; i < m_Depth.size(); ++i) {
        m_Depth[i] = std::min(m_Depth[i], m_MoreDepth[i]);
      }
    } else {
      splatCells(m_Depth);
    }
  } else {
    splatBlocks();
    if (byCells) {
      splatCells(m_Depth);
    }
  }
}

} // namespace detail
} // namespace depvr
