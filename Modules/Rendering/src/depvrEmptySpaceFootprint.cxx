#include "depvrEmptySpaceFootprint.h"
#include "depvrRayKernel.h"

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

/** The cells' splat of one frame: each cell's corner (x, y, z) maps to column, row and depth
 * P0 + P (x, y, z), its unit box to those plus [low, high]. */
struct CellSplat
{
  double P[3][3];
  double P0[3];
  double Low[3];
  double High[3];
  double Width;  // pixels, as doubles
  double Height;
  long Columns;
  long Rows;
  uint32_t Behind; // the neighbours one step back along the view (NeighbourBit)
};

/** The depth a cell whose nearest corner lies at tmin writes: twice the blocks' margin earlier,
 * so that the float's rounding (6e-8 relative) keeps more than theirs. Both splats use it. */
inline float
CellDepth(double tmin)
{
  return static_cast<float>(tmin - 2e-6 * (1.0 + std::abs(tmin)));
}

/** The depth of a cell's nearest corner tmin on the pixels [cLo, cHi] x [rLo, rHi]. */
inline void
SplatRectangle(const CellSplat & p, long cLo, long cHi, long rLo, long rHi, double tmin, float * depths)
{
  const float depth = CellDepth(tmin);
  for (long r = rLo; r <= rHi; ++r) {
    float * pixels = depths + static_cast<std::size_t>(r) * static_cast<std::size_t>(p.Columns);
    for (long c = cLo; c <= cHi; ++c) {
      pixels[c] = std::min(pixels[c], depth);
    }
  }
}

/** One cell's splat, if its `hidden` neighbours include one behind it. */
inline void
SplatCell(const CellSplat & p, double x, double y, double z, uint32_t hidden, float * depths)
{
  if (!(hidden & p.Behind)) {
    return;
  }
  const double col = p.P0[0] + p.P[0][0] * x + p.P[0][1] * y + p.P[0][2] * z;
  const double row = p.P0[1] + p.P[1][0] * x + p.P[1][1] * y + p.P[1][2] * z;
  const double c0 = col + p.Low[0], c1 = col + p.High[0], r0 = row + p.Low[1], r1 = row + p.High[1];
  // Pixels c with c0 <= c <= c1 (and rows alike), inside the picture.
  if (!(c1 >= 0.0 && r1 >= 0.0 && c0 <= p.Width - 1.0 && r0 <= p.Height - 1.0)) {
    return;
  }
  // Truncation is floor for the non-negative values here; c0 + 1 > 0 after the test above
  // only when c0 > -1, so clamp first.
  auto up = [](double v) { // the ceiling of v > 0
    return static_cast<long>(v) + (static_cast<double>(static_cast<long>(v)) < v ? 1 : 0);
  };
  const long cLo = c0 <= 0.0 ? 0 : up(c0);
  const long rLo = r0 <= 0.0 ? 0 : up(r0);
  const long cHi = c1 >= p.Width - 1.0 ? p.Columns - 1 : static_cast<long>(c1);
  const long rHi = r1 >= p.Height - 1.0 ? p.Rows - 1 : static_cast<long>(r1);
  if (cLo > cHi || rLo > rHi) {
    return; // between pixel centres
  }
  const double tmin = p.P0[2] + p.P[2][0] * x + p.P[2][1] * y + p.P[2][2] * z + p.Low[2];
  SplatRectangle(p, cLo, cHi, rLo, rHi, tmin, depths);
}

/** Four cells' coordinates along one axis, as doubles. */
__attribute__((target("avx2"), always_inline)) inline __m256d
FourCoordinates(const uint16_t * at)
{
  return _mm256_cvtepi32_pd(_mm_cvtepu16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i *>(at))));
}

/** ((p0 + m0 x) + m1 y) + m2 z, four lanes wide: the scalar sum's order. */
__attribute__((target("avx2"), always_inline)) inline __m256d
FourAffine(double p0, const double m[3], __m256d x, __m256d y, __m256d z)
{
  __m256d v = _mm256_add_pd(_mm256_set1_pd(p0), _mm256_mul_pd(_mm256_set1_pd(m[0]), x));
  v = _mm256_add_pd(v, _mm256_mul_pd(_mm256_set1_pd(m[1]), y));
  return _mm256_add_pd(v, _mm256_mul_pd(_mm256_set1_pd(m[2]), z));
}

/** SplatRectangle four pixels of a row at a time: the pixels past the rectangle's right edge
 * take min(pixel, +inf), which changes nothing (up to three floats past the picture, which the
 * depths keep as padding: kRowPadding). */
__attribute__((target("avx2"), always_inline)) inline void
SplatRectangleFour(const CellSplat & p, long cLo, long cHi, long rLo, long rHi, double tmin, float * depths)
{
  const __m128 depth = _mm_set1_ps(CellDepth(tmin));
  const __m128 infinity = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  for (long r = rLo; r <= rHi; ++r) {
    float * pixels = depths + static_cast<std::size_t>(r) * static_cast<std::size_t>(p.Columns);
    for (long c = cLo; c <= cHi; c += 4) {
      const __m128 past = _mm_castsi128_ps(_mm_cmpgt_epi32(lane, _mm_set1_epi32(static_cast<int>(cHi - c))));
      // min(depth, pixel) as std::min(pixel, depth): the pixel unless depth is smaller.
      const __m128 value = _mm_blendv_ps(depth, infinity, past);
      _mm_storeu_ps(pixels + c, _mm_min_ps(value, _mm_loadu_ps(pixels + c)));
    }
  }
}

/** SplatCell for cells [first, last), four at a time: the same products and sums in the same
 * order, the same tests, and ceil / floor for the truncations they stand for (the values are
 * non-negative where they count), so the same rectangles and depths bit for bit. */
__attribute__((target("avx2"))) void
SplatCellsFourAtATime(const CellSplat & p, const uint16_t * X, const uint16_t * Y, const uint16_t * Z,
                      const uint32_t * hidden, std::size_t first, std::size_t last, float * depths)
{
  const __m256d zero = _mm256_setzero_pd();
  const __m256d lastColumn = _mm256_set1_pd(p.Width - 1.0), lastRow = _mm256_set1_pd(p.Height - 1.0);
  const __m128i behind = _mm_set1_epi32(static_cast<int>(p.Behind));
  std::size_t q = first;
  for (; q + 4 <= last; q += 4) {
    const __m128i h = _mm_and_si128(_mm_loadu_si128(reinterpret_cast<const __m128i *>(hidden + q)), behind);
    const int splatted = ~_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(h, _mm_setzero_si128()))) & 15;
    if (!splatted) {
      continue;
    }
    const __m256d x = FourCoordinates(X + q), y = FourCoordinates(Y + q), z = FourCoordinates(Z + q);
    const __m256d col = FourAffine(p.P0[0], p.P[0], x, y, z);
    const __m256d row = FourAffine(p.P0[1], p.P[1], x, y, z);
    const __m256d c0 = _mm256_add_pd(col, _mm256_set1_pd(p.Low[0]));
    const __m256d c1 = _mm256_add_pd(col, _mm256_set1_pd(p.High[0]));
    const __m256d r0 = _mm256_add_pd(row, _mm256_set1_pd(p.Low[1]));
    const __m256d r1 = _mm256_add_pd(row, _mm256_set1_pd(p.High[1]));
    const __m256d fromStart =
      _mm256_and_pd(_mm256_cmp_pd(c1, zero, _CMP_GE_OQ), _mm256_cmp_pd(r1, zero, _CMP_GE_OQ));
    const __m256d beforeEnd =
      _mm256_and_pd(_mm256_cmp_pd(c0, lastColumn, _CMP_LE_OQ), _mm256_cmp_pd(r0, lastRow, _CMP_LE_OQ));
    const __m256d inside = _mm256_and_pd(fromStart, beforeEnd);
    int lanes = splatted & _mm256_movemask_pd(inside);
    if (!lanes) {
      continue;
    }
    // cLo: 0 at or below 0, else the ceiling; cHi: the last column from it on, else the floor.
    alignas(16) int32_t bounds[4][4];
    _mm_store_si128(reinterpret_cast<__m128i *>(bounds[0]),
                    _mm256_cvttpd_epi32(_mm256_max_pd(_mm256_ceil_pd(c0), zero)));
    _mm_store_si128(reinterpret_cast<__m128i *>(bounds[1]),
                    _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_floor_pd(c1), lastColumn)));
    _mm_store_si128(reinterpret_cast<__m128i *>(bounds[2]),
                    _mm256_cvttpd_epi32(_mm256_max_pd(_mm256_ceil_pd(r0), zero)));
    _mm_store_si128(reinterpret_cast<__m128i *>(bounds[3]),
                    _mm256_cvttpd_epi32(_mm256_min_pd(_mm256_floor_pd(r1), lastRow)));
    alignas(32) double tmin[4];
    _mm256_store_pd(tmin, _mm256_add_pd(FourAffine(p.P0[2], p.P[2], x, y, z), _mm256_set1_pd(p.Low[2])));
    for (; lanes; lanes &= lanes - 1) {
      const int l = __builtin_ctz(static_cast<unsigned int>(lanes));
      const long cLo = bounds[0][l], cHi = bounds[1][l], rLo = bounds[2][l], rHi = bounds[3][l];
      if (cLo > cHi || rLo > rHi) {
        continue; // between pixel centres
      }
      SplatRectangleFour(p, cLo, cHi, rLo, rHi, tmin[l], depths);
    }
  }
  for (; q < last; ++q) {
    SplatCell(p, X[q], Y[q], Z[q], hidden[q], depths);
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
  ClearSurfaceCells();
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
  std::vector<SurfaceCell> lower;
  search(0, middle, lower);
  if (upperThread.joinable()) {
    upperThread.join();
  } else {
    search(middle, sz - 1, upper);
  }
  if (lower.size() + upper.size() > cap) {
    m_CellsUsable = false;
    return false;
  }
  const std::size_t count = lower.size() + upper.size();
  m_CellX.reserve(count);
  m_CellY.reserve(count);
  m_CellZ.reserve(count);
  m_CellHidden.reserve(count);
  for (const std::vector<SurfaceCell> * part : { &lower, &upper }) {
    for (const SurfaceCell & cell : *part) {
      m_CellX.push_back(cell.X);
      m_CellY.push_back(cell.Y);
      m_CellZ.push_back(cell.Z);
      m_CellHidden.push_back(cell.Hidden);
    }
  }
  return true;
}

void EmptySpaceFootprint::ClearSurfaceCells()
{
  for (std::vector<uint16_t> * field : { &m_CellX, &m_CellY, &m_CellZ }) {
    field->clear();
    field->shrink_to_fit();
  }
  m_CellHidden.clear();
  m_CellHidden.shrink_to_fit();
}

void EmptySpaceFootprint::Compute(const EmptySpaceGrid & grid,
                                  const VolumeView & v,
                                  const CameraFrame & frame,
                                  const EmptySpaceGrid * cells,
                                  const EmptySpaceGrid * moreCells,
                                  bool parallel,
                                  bool vectorize)
{
  m_Width = frame.Width;
  m_Height = frame.Height;
  const std::size_t pixels = static_cast<std::size_t>(m_Width) * m_Height;
  m_Depth.assign(pixels + kRowPadding, std::numeric_limits<float>::infinity());
  m_Exit.assign(pixels, -std::numeric_limits<float>::infinity());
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
  CellSplat p;
  for (int a = 0; a < 3; ++a) {
    p.P[0][a] = L[0][a] * inverse;  // column
    p.P[1][a] = -L[1][a] * inverse; // row
    p.P[2][a] = L[2][a];            // depth
  }
  p.P0[0] = L0[0] * inverse + 0.5 * m_Width - 0.5;
  p.P0[1] = 0.5 * m_Height - 0.5 - L0[1] * inverse;
  p.P0[2] = L0[2];
  for (int j = 0; j < 3; ++j) {
    p.Low[j] = p.High[j] = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double lo = p.P[j][a] * -1e-6, hi = p.P[j][a] * (1.0 + 1e-6);
      p.Low[j] += std::min(lo, hi);
      p.High[j] += std::max(lo, hi);
    }
  }
  // Up to kPixelTolerance for rounding, as the blocks' rectangles.
  constexpr double kPixelTolerance = 1e-6;
  p.Low[0] -= kPixelTolerance;
  p.Low[1] -= kPixelTolerance;
  p.High[0] += kPixelTolerance;
  p.High[1] += kPixelTolerance;
  p.Width = static_cast<double>(m_Width);
  p.Height = static_cast<double>(m_Height);
  p.Columns = static_cast<long>(m_Width);
  p.Rows = static_cast<long>(m_Height);
  // Only the cells that can start a ray in this view (`behind`, as for the blocks).
  p.Behind = behind;
  const bool fourAtATime = vectorize && HasAVX2();
  const std::size_t count = m_CellX.size();
  for (std::size_t first = nextChunk.fetch_add(kChunk); first < count; first = nextChunk.fetch_add(kChunk)) {
    const std::size_t last = std::min(first + kChunk, count);
    if (fourAtATime) {
      SplatCellsFourAtATime(p, m_CellX.data(), m_CellY.data(), m_CellZ.data(), m_CellHidden.data(), first,
                            last, depths.data());
      continue;
    }
    for (std::size_t q = first; q < last; ++q) {
      SplatCell(p, m_CellX[q], m_CellY[q], m_CellZ[q], m_CellHidden[q], depths.data());
    }
  }
  };
  // The blocks write only the exits and the cells only the depths: with threads to spare, the
  // cells' splat runs beside the blocks' (single-threaded set-up was a twentieth of a preview
  // frame), and the calling thread joins it when the blocks are done, into depths of its own
  // that are merged after (the split by chunks balances views and sizes alike).
  if (byCells && parallel) {
    // Allocated before the thread starts: a throw while it runs would end the process.
    m_MoreDepth.assign(pixels + kRowPadding, std::numeric_limits<float>::infinity());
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
      for (std::size_t i = 0; i < pixels; ++i) {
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
