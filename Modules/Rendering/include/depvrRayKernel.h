#ifndef depvrRayKernel_h
#define depvrRayKernel_h

#include "depvrCPU.h"
#include "depvrClassificationTable.h"
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <immintrin.h>

namespace depvr
{
namespace detail
{
/** std::floor and std::ceil, the same values, inline: without SSE4.1 (Debian's x86-64 baseline)
 * they are library calls, and rays take several per set-up and one per leap. Exact for
 * |x| < 2^52, where doubles are integers or truncate exactly; beyond that, and for NaN, the
 * library's. */
inline double
Floor(double x)
{
  if (!(std::abs(x) < 4.0e15))
  {
    return std::floor(x);
  }
  const double t = static_cast<double>(static_cast<long>(x));
  return t > x ? t - 1.0 : t;
}

/** std::ceil, the same values, inline (see Floor). */
inline double
Ceil(double x)
{
  if (!(std::abs(x) < 4.0e15))
  {
    return std::ceil(x);
  }
  const double t = static_cast<double>(static_cast<long>(x));
  return t < x ? t + 1.0 : t;
}

/** A volume as the inner loop sees it: raw voxels, strides, and the world -> continuous index
 * map idx = M * p + O. No virtual calls, no allocation.
 * \ingroup depvrRendering */
struct VolumeView
{
  /** The first voxel. */
  const float * Data{ nullptr };
  /** Voxels per axis. */
  long Size[3]{ 0, 0, 0 };
  /** Offset in voxels to the next voxel per axis. */
  long Stride[3]{ 0, 0, 0 };
  /** Last cell index per axis: Size - 2, or 0 on axes of one voxel. */
  long Hi[3]{ 0, 0, 0 };   // last cell index per axis: Size - 2, or 0 on axes of one voxel
  /** Offset to the next voxel per axis: Stride, or 0 on axes of one voxel. */
  long Next[3]{ 0, 0, 0 }; // offset to the next voxel per axis: Stride, or 0 on axes of one voxel

  // Cells with I[a] - 1 in [0, InteriorSpan[a]] on every axis are a voxel away from every face
  // (ComputeCellDifferences); HasInterior is false when no cell is, or x is not stored fastest.
  /** Cells with I[a] - 1 in [0, InteriorSpan[a]] on every axis are a voxel away from every face (ComputeCellDifferences). */
  unsigned long InteriorSpan[3]{ 0, 0, 0 };
  /** False when no cell is a voxel away from every face, or x is not stored fastest. */
  bool HasInterior{ false };

  /** Fills Hi, Next and the interior from Size and Stride. */
  void
  Finish()
  {
    HasInterior = Stride[0] == 1;
    for (int a = 0; a < 3; ++a)
    {
      Hi[a] = Size[a] > 1 ? Size[a] - 2 : 0;
      Next[a] = Size[a] > 1 ? Stride[a] : 0;
      HasInterior = HasInterior && Size[a] >= 4;
      InteriorSpan[a] = Size[a] >= 4 ? static_cast<unsigned long>(Size[a] - 4) : 0;
    }
  }
  /** The world (LPS mm) -> continuous index matrix M of idx = M * p + O. */
  double M[3][3]{ { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  /** The offset O of idx = M * p + O. */
  double O[3]{ 0, 0, 0 };
};

/** The 8-voxel cell around a continuous index, clamped so the domain's faces are sampled.
 * \ingroup depvrRendering */
struct Cell
{
  /** Linear index of the cell's first voxel. */
  long Base;
  /** Index of the cell's first voxel per axis. */
  long I[3]; // index of the cell's first voxel per axis
  /** Offsets to the next voxel per axis (0 on axes of one voxel). */
  long D[3]; // offsets to the next voxel per axis (0 on axes of one voxel)
  /** The position's fraction beyond the first voxel per axis, in [0, 1]. */
  float F[3];
};

/** Index-space tolerance for rays that lie on a face of the domain. */
constexpr double kFaceTolerance = 1e-9;

/** The cell of a continuous index, all but its offsets D, which depend on the volume only:
 * loops that locate many samples set them once (SetCellOffsets) instead of per sample. Positions
 * lie inside the domain up to kFaceTolerance, so the weight x - i stays in [0, 1] up to that
 * tolerance and needs no clamp. */
inline void
LocateCellIndex(const VolumeView & v, const double idx[3], Cell & c)
{
  long base = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double x = idx[a];
    long i = static_cast<long>(x); // x >= -tolerance, so truncation is floor or 0
    i = i < 0 ? 0 : i;
    i = i > v.Hi[a] ? v.Hi[a] : i;
    c.F[a] = static_cast<float>(x - static_cast<double>(i));
    c.I[a] = i;
    base += i * v.Stride[a];
  }
  c.Base = base;
}

/** Sets the cell's offsets D from volume v (they depend on the volume only). */
inline void
SetCellOffsets(const VolumeView & v, Cell & c)
{
  for (int a = 0; a < 3; ++a)
  {
    c.D[a] = v.Next[a];
  }
}

/** A cell of volume v with its offsets set, for LocateCellIndex. */
inline Cell
CellOf(const VolumeView & v)
{
  Cell c{};
  SetCellOffsets(v, c);
  return c;
}

/** The cell of a continuous index. */
inline void
LocateCell(const VolumeView & v, const double idx[3], Cell & c)
{
  SetCellOffsets(v, c);
  LocateCellIndex(v, idx, c);
}

/** Trilinear interpolation at cell c of component `component` of voxels of `components`
 * interleaved floats starting at d. */
inline float
Trilinear(const float * d, const Cell & c, int components = 1, int component = 0)
{
  const long b = c.Base * components + component;
  const long dx = c.D[0] * components, dy = c.D[1] * components, dz = c.D[2] * components;
  const float fx = c.F[0], fy = c.F[1], fz = c.F[2];
  const float c00 = d[b] + fx * (d[b + dx] - d[b]);
  const float c10 = d[b + dy] + fx * (d[b + dy + dx] - d[b + dy]);
  const float c01 = d[b + dz] + fx * (d[b + dz + dx] - d[b + dz]);
  const float c11 = d[b + dz + dy] + fx * (d[b + dz + dy + dx] - d[b + dz + dy]);
  const float c0 = c00 + fy * (c10 - c00);
  const float c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

/** Whether LocateBatch and TrilinearBatch serve volume v: x runs fastest, with two voxels or
 * more (a cell's pair along x is one load), and every voxel index fits in 32 bits (with room for
 * the offsets to a cell's far corner). */
inline bool
BatchLocatable(const VolumeView & v)
{
  // In double: the product of three sizes can overflow a long.
  const double limit = 1073741824.0; // 2^30
  double last = 0.0;                 // the largest voxel index
  for (int a = 0; a < 3; ++a)
  {
    if (!(v.Size[a] >= 1 && static_cast<double>(v.Size[a]) < limit && static_cast<double>(v.Stride[a]) < limit))
    {
      return false;
    }
    last += static_cast<double>(v.Size[a] - 1) * static_cast<double>(v.Stride[a]);
  }
  return v.Stride[0] == 1 && v.Size[0] >= 2 && last < limit;
}

/** The cells of four consecutive samples k .. k+3 of one ray, lane by lane, and their
 * interpolated values in up to two volumes on one grid.
 * \ingroup depvrRendering */
struct CellBatch
{
  /** Cell index per axis and lane (Cell::I). */
  alignas(16) int32_t I[3][4];
  /** Fraction per axis and lane (Cell::F). */
  alignas(16) float F[3][4];
  /** Each lane's Cell::Base. */
  alignas(16) int32_t Base[4];
  /** EmptySpaceGrid::BlockOf of each lane's cell. */
  alignas(16) int32_t Block[4]; // EmptySpaceGrid::BlockOf of each lane's cell
  /** Interpolated value per volume slot and lane. */
  alignas(16) float Value[2][4];
  // ClassificationTable::PositionsOf of Value[slot], where the loop computed them.
  /** ClassificationTable::PositionsOf index of Value[slot], where the loop computed them. */
  alignas(16) int32_t TableIndex[2][4];
  /** ClassificationTable::PositionsOf fraction of Value[slot]. */
  alignas(16) float TableFraction[2][4];
  /** Bit l set where lane l's value in that slot is finite. */
  unsigned int Finite[2]{ 0, 0 };

  /** Lane l as a Cell (whose offsets D were set by CellOf). */
  void
  CellAt(int l, Cell & c) const
  {
    for (int a = 0; a < 3; ++a)
    {
      c.I[a] = I[a][l];
      c.F[a] = F[a][l];
    }
    c.Base = Base[l];
  }
};

/** LocateBatch's constants of a volume and a grid, broadcast once per ray instead of per batch
 * (the batch's stores may alias them, so the compiler loaded them again for every batch).
 * \ingroup depvrRendering */
struct BatchGrid
{
  /** VolumeView::Hi per axis, in every lane. */
  __m128i Hi[3];
  /** VolumeView::Stride of y and z, in every lane. */
  __m128i Stride[2]; // of y and z
  /** Blocks along x and y of the empty-space grid, in every lane. */
  __m128i Blocks[2]; // blocks along x and y

  /** For volume v, and blocks[0..1], the blocks per axis of the grid whose BlockOf is wanted. */
  __attribute__((target("avx2"), always_inline)) BatchGrid(const VolumeView & v, const unsigned long blocks[2])
  {
    for (int a = 0; a < 3; ++a)
    {
      Hi[a] = _mm_set1_epi32(static_cast<int>(v.Hi[a]));
    }
    Stride[0] = _mm_set1_epi32(static_cast<int>(v.Stride[1]));
    Stride[1] = _mm_set1_epi32(static_cast<int>(v.Stride[2]));
    Blocks[0] = _mm_set1_epi32(static_cast<int>(blocks[0]));
    Blocks[1] = _mm_set1_epi32(static_cast<int>(blocks[1]));
  }
};

/** LocateCellIndex of the index positions origin + (k + l) * delta, l = 0..3, four lanes wide:
 * the same operations on the same numbers (a product, then a sum, truncation, clamp, and the
 * weight rounded once to float), so the same cells and weights bit for bit, with the blocks
 * (kBlock = 4 cells) of the grid that `g` was made for. Requires BatchLocatable(v). */
__attribute__((target("avx2"), always_inline)) inline void
LocateBatch(const BatchGrid & g, const double origin[3], const double delta[3], long k, CellBatch & b)
{
  const __m256d kd = _mm256_add_pd(_mm256_set1_pd(static_cast<double>(k)), _mm256_setr_pd(0.0, 1.0, 2.0, 3.0));
  __m128i i[3];
  for (int a = 0; a < 3; ++a)
  {
    const __m256d x = _mm256_add_pd(_mm256_set1_pd(origin[a]), _mm256_mul_pd(kd, _mm256_set1_pd(delta[a])));
    __m128i t = _mm256_cvttpd_epi32(x);
    t = _mm_max_epi32(t, _mm_setzero_si128());
    t = _mm_min_epi32(t, g.Hi[a]);
    const __m128 f = _mm256_cvtpd_ps(_mm256_sub_pd(x, _mm256_cvtepi32_pd(t)));
    _mm_store_si128(reinterpret_cast<__m128i *>(b.I[a]), t);
    _mm_store_ps(b.F[a], f);
    i[a] = t;
  }
  const __m128i base =
    _mm_add_epi32(_mm_add_epi32(i[0], _mm_mullo_epi32(i[1], g.Stride[0])), _mm_mullo_epi32(i[2], g.Stride[1]));
  _mm_store_si128(reinterpret_cast<__m128i *>(b.Base), base);
  // Blocks of 4 cells per axis (EmptySpaceGrid::kBlock, asserted there).
  const __m128i bz = _mm_srli_epi32(i[2], 2), by = _mm_srli_epi32(i[1], 2), bx = _mm_srli_epi32(i[0], 2);
  const __m128i block =
    _mm_add_epi32(bx, _mm_mullo_epi32(g.Blocks[0], _mm_add_epi32(by, _mm_mullo_epi32(g.Blocks[1], bz))));
  _mm_store_si128(reinterpret_cast<__m128i *>(b.Block), block);
}

/** LocateBatch for volume v and a grid with blocks[0..1] blocks along x and y. */
__attribute__((target("avx2"), always_inline)) inline void
LocateBatch(const VolumeView & v, const double origin[3], const double delta[3], long k,
            const unsigned long blocks[2], CellBatch & b)
{
  LocateBatch(BatchGrid(v, blocks), origin, delta, k, b);
}

/** The four lanes' lerps along x of the voxel pairs p[o], p[o + 1], from one 8-byte load per
 * lane: half the loads and inserts of loading the eight values one by one. */
__attribute__((target("avx2"), always_inline)) inline __m128
LerpPairsX(const float * p0, const float * p1, const float * p2, const float * p3, long o, __m128 fx)
{
  // __m64 may alias float.
  const __m128 a01 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64 *>(p0 + o)),
                                  reinterpret_cast<const __m64 *>(p1 + o));
  const __m128 a23 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64 *>(p2 + o)),
                                  reinterpret_cast<const __m64 *>(p3 + o));
  const __m128 lo = _mm_shuffle_ps(a01, a23, _MM_SHUFFLE(2, 0, 2, 0));
  const __m128 hi = _mm_shuffle_ps(a01, a23, _MM_SHUFFLE(3, 1, 3, 1));
  return _mm_add_ps(lo, _mm_mul_ps(fx, _mm_sub_ps(hi, lo)));
}

/** Trilinear of the four lanes' cells in `data` (a volume of the grid the batch was located in),
 * into b.Value[slot]: Trilinear's operations lane by lane. Requires BatchLocatable of the grid. */
__attribute__((target("avx2"), always_inline)) inline void
TrilinearBatch(const float * data, const long next[3], CellBatch & b, int slot)
{
  const long dy = next[1], dz = next[2];
  const float * p0 = data + b.Base[0];
  const float * p1 = data + b.Base[1];
  const float * p2 = data + b.Base[2];
  const float * p3 = data + b.Base[3];
  const __m128 fx = _mm_load_ps(b.F[0]), fy = _mm_load_ps(b.F[1]), fz = _mm_load_ps(b.F[2]);
  auto lerp = [](__m128 a, __m128 c, __m128 f) { return _mm_add_ps(a, _mm_mul_ps(f, _mm_sub_ps(c, a))); };
  // A cell's two voxels along x are adjacent (BatchLocatable).
  const __m128 c00 = LerpPairsX(p0, p1, p2, p3, 0, fx);
  const __m128 c10 = LerpPairsX(p0, p1, p2, p3, dy, fx);
  const __m128 c01 = LerpPairsX(p0, p1, p2, p3, dz, fx);
  const __m128 c11 = LerpPairsX(p0, p1, p2, p3, dz + dy, fx);
  const __m128 c0 = lerp(c00, c10, fy);
  const __m128 c1 = lerp(c01, c11, fy);
  _mm_store_ps(b.Value[slot], lerp(c0, c1, fz));
}

/** The ray p(t) = P + t * D in a volume's index space: idx(t) = A + t * B.
 * \ingroup depvrRendering */
struct IndexRay
{
  /** Continuous index at t = 0. */
  double A[3];
  /** Change of the continuous index per mm of t. */
  double B[3];
  /** 1 / B, or 0 where B is 0: leaps multiply instead of dividing. */
  double InvB[3]; // 1 / B, or 0 where B is 0: leaps multiply instead of dividing
};

/** The ray through world point p (LPS mm) along dir in v's index space. */
inline IndexRay
ToIndexRay(const VolumeView & v, const double p[3], const double dir[3])
{
  IndexRay r;
  for (int i = 0; i < 3; ++i)
  {
    r.A[i] = v.O[i] + v.M[i][0] * p[0] + v.M[i][1] * p[1] + v.M[i][2] * p[2];
    r.B[i] = v.M[i][0] * dir[0] + v.M[i][1] * dir[1] + v.M[i][2] * dir[2];
    r.InvB[i] = std::abs(r.B[i]) < 1e-300 ? 0.0 : 1.0 / r.B[i];
  }
  return r;
}

/** The ray through p with the direction terms (B, InvB) of `direction`, which all rays of an
 * orthographic frame share: only A is computed per ray. */
inline IndexRay
ToIndexRay(const VolumeView & v, const double p[3], const IndexRay & direction)
{
  IndexRay r = direction;
  for (int i = 0; i < 3; ++i)
  {
    r.A[i] = v.O[i] + v.M[i][0] * p[0] + v.M[i][1] * p[1] + v.M[i][2] * p[2];
  }
  return r;
}

/** Parameter interval [t0, t1] where the ray is inside the box of voxel centres. */
inline bool
ClipToDomain(const VolumeView & v, const IndexRay & r, double & t0, double & t1)
{
  t0 = -HUGE_VAL;
  t1 = HUGE_VAL;
  for (int a = 0; a < 3; ++a)
  {
    const double hi = static_cast<double>(v.Size[a] - 1);
    if (std::abs(r.B[a]) < 1e-300)
    {
      if (r.A[a] < -kFaceTolerance || r.A[a] > hi + kFaceTolerance)
      {
        return false;
      }
      continue;
    }
    // InvB, not a division: the faces carry kFaceTolerance, far above the ulp this costs.
    double ta = (-kFaceTolerance - r.A[a]) * r.InvB[a];
    double tb = (hi + kFaceTolerance - r.A[a]) * r.InvB[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

/** The samples k = 0..Last of one ray at t_k = T0 + k * Step, and the path length each one
 * stands for: Step inside, half a step plus the remainder at the domain's ends.
 * \ingroup depvrRendering */
struct SampleRange
{
  /** Ray parameter of sample 0, mm. */
  double T0;
  /** Distance between samples, mm. */
  double Step;
  /** 1 / Step. */
  double InvStep;
  /** Index of the last sample. */
  long Last;           // index of the last sample
  /** Path (mm) of sample 0. */
  double FirstWeight;  // path (mm) of sample 0
  /** Path (mm) of sample Last (when Last > 0). */
  double LastWeight;   // path (mm) of sample Last (when Last > 0)

  /** Path (mm) that sample k stands for. */
  double
  Weight(long k) const
  {
    return k == 0 ? FirstWeight : (k == Last ? LastWeight : Step);
  }
};

/** With inverseStep = 1 / step, computed once for all the rays of a frame. */
inline SampleRange
MakeSampleRange(double t0, double t1, double step, double inverseStep)
{
  SampleRange s;
  s.T0 = t0;
  s.Step = step;
  s.InvStep = inverseStep;
  const double length = std::max(0.0, t1 - t0);
  s.Last = static_cast<long>(Floor(length * s.InvStep + 1e-9));
  if (s.Last == 0)
  {
    s.FirstWeight = length;
    s.LastWeight = length;
  }
  else
  {
    const double remainder = std::max(0.0, length - static_cast<double>(s.Last) * step);
    s.FirstWeight = 0.5 * step;
    s.LastWeight = 0.5 * step + remainder;
  }
  return s;
}

/** MakeSampleRange with the inverse step computed here. */
inline SampleRange
MakeSampleRange(double t0, double t1, double step)
{
  return MakeSampleRange(t0, t1, step, 1.0 / step);
}

/** Front-to-back "over" accumulation of premultiplied colour.
 * \ingroup depvrRendering */
struct Accumulator
{
  /** \var Accumulator::G
   * Accumulated premultiplied green. */
  /** \var Accumulator::B
   * Accumulated premultiplied blue. */
  /** \var Accumulator::A
   * Accumulated opacity, 0 to 1. */
  /** Accumulated premultiplied red. */
  float R{ 0 }, G{ 0 }, B{ 0 }, A{ 0 };

  /** Composites a sample of opacity alpha and unpremultiplied colour (r, g, b) behind what is accumulated. */
  void
  Add(float alpha, float r, float g, float b)
  {
    const float w = (1.0f - A) * alpha;
    R += w * r;
    G += w * g;
    B += w * b;
    A += w;
  }

  /** Add of the colour in lanes 0..2 of `rgb1`, whose lane 3 is 1: the same operations four
   * lanes wide (A += w * 1 is A += w). */
  void
  AddRGB1(float alpha, __m128 rgb1)
  {
    const float w = (1.0f - A) * alpha;
    float * p = reinterpret_cast<float *>(this); // R, G, B, A (asserted below)
    _mm_storeu_ps(p, _mm_add_ps(_mm_loadu_ps(p), _mm_mul_ps(_mm_set1_ps(w), rgb1)));
  }
};
static_assert(sizeof(Accumulator) == 4 * sizeof(float) && offsetof(Accumulator, R) == 0 &&
                offsetof(Accumulator, G) == 4 && offsetof(Accumulator, B) == 8 && offsetof(Accumulator, A) == 12,
              "R, G, B, A load as one vector");

/** SampleAlpha of a finite value at table entry `index` plus `fraction`. */
inline float
SampleAlphaAtIndex(const ClassificationTable & table, unsigned int index, float fraction, bool interior, double weight)
{
  if (interior)
  {
    return table.AlphaStepAtIndex(index, fraction);
  }
  ClassificationTable::Entry e;
  table.EntryAt(index, fraction, e);
  return static_cast<float>(ClassificationTable::CorrectOpacity(e.AlphaPerMm, weight));
}

/** Opacity of a sample: the table's step opacity inside, the exact correction at the ends. */
inline float
SampleAlpha(const ClassificationTable & table, float value, bool interior, double weight, unsigned int & index,
            float & fraction)
{
  if (!std::isfinite(value))
  {
    // NaN and +-Inf voxels are empty (docs/conventions.md): any sample whose trilinear stencil meets one.
    index = 0;
    fraction = 0.0f;
    return 0.0f;
  }
  const float alphaStep = table.AlphaStepAt(table.Position(value), index, fraction);
  return interior ? alphaStep : SampleAlphaAtIndex(table, index, fraction, false, weight);
}

/** The central differences at a cell's eight voxels along each axis (one-sided on the domain's
 * faces, 0 along axes of one voxel): Row[a][q1][q2][0..1] is the derivative along axis a at the
 * two voxels of the row across the other axes b1 = a+1, b2 = a+2 (mod 3). They depend on the
 * cell only, so consecutive samples in one cell (about half of them at half-voxel steps) share
 * them.
 * \ingroup depvrRendering */
struct CellGradients
{
  /** The cell these belong to (-1: none yet). */
  long Base{ -1 }; // the cell these belong to (-1: none yet)
  /** The derivatives, Row[a][q1][q2][0..1] as above. */
  float Row[3][2][2][2];
  // The volume's world -> index matrix in float, for the per-sample product; rows padded with a
  // zero to load as vectors.
  /** The volume's world -> index matrix in float, rows padded with a zero to load as vectors. */
  alignas(16) float M[3][4]{};

  CellGradients() = default;

  /** A cache for the cells of volume v: its matrix is converted once, not per cell. */
  explicit CellGradients(const VolumeView & v) { SetMatrix(v); }

  /** Converts v's world -> index matrix to float (M). */
  void
  SetMatrix(const VolumeView & v)
  {
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        M[i][j] = static_cast<float>(v.M[i][j]);
      }
    }
  }
};

/** The differences of a cell at least one voxel away from every face (all of them central):
 * the rows along x are four adjacent voxels and the rows along y and z pairs of adjacent
 * voxels, so it takes 20 vector loads instead of 48 scalar ones, and each subtraction and
 * halving runs four lanes wide. The same operations on the same numbers as the scalar loop. */
inline __attribute__((always_inline)) void
ComputeInteriorCellGradients(const float * d, const Cell & c, CellGradients & out)
{
  const long sy = c.D[1], sz = c.D[2];
  const __m128 half = _mm_set1_ps(0.5f);
  auto pair = [d](long at) { return _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64 *>(d + at)); };
  // Along x: Row[0][q1 (y)][q2 (z)] from the rows x-1 .. x+2 at (y+q1, z) and (y+q1, z+1).
  for (int q1 = 0; q1 < 2; ++q1)
  {
    const long at = c.Base - 1 + (q1 ? sy : 0);
    const __m128 u0 = _mm_loadu_ps(d + at);
    const __m128 u1 = _mm_loadu_ps(d + at + sz);
    const __m128 hi = _mm_shuffle_ps(u0, u1, _MM_SHUFFLE(3, 2, 3, 2)); // d1 d2 of both rows
    const __m128 lo = _mm_shuffle_ps(u0, u1, _MM_SHUFFLE(1, 0, 1, 0)); // dm d0 of both rows
    _mm_storeu_ps(&out.Row[0][q1][0][0], _mm_mul_ps(_mm_sub_ps(hi, lo), half));
  }
  // Along y: Row[1][q1 (z)][q2 (x)], from the x-pairs at y-1 .. y+2.
  for (int q1 = 0; q1 < 2; ++q1)
  {
    const long at = c.Base + (q1 ? sz : 0);
    const __m128 hi = _mm_unpacklo_ps(pair(at + sy), pair(at + 2 * sy)); // d1 d2 at x, then x+1
    const __m128 lo = _mm_unpacklo_ps(pair(at - sy), pair(at));          // dm d0 at x, then x+1
    _mm_storeu_ps(&out.Row[1][q1][0][0], _mm_mul_ps(_mm_sub_ps(hi, lo), half));
  }
  // Along z: Row[2][q1 (x)][q2 (y)], from the x-pairs at z-1 .. z+2 of rows y and y+1.
  __m128 g[2];
  for (int q2 = 0; q2 < 2; ++q2)
  {
    const long at = c.Base + (q2 ? sy : 0);
    const __m128 hi = _mm_unpacklo_ps(pair(at + sz), pair(at + 2 * sz));
    const __m128 lo = _mm_unpacklo_ps(pair(at - sz), pair(at));
    g[q2] = _mm_mul_ps(_mm_sub_ps(hi, lo), half); // at x: k0 k1, at x+1: k0 k1
  }
  _mm_storeu_ps(&out.Row[2][0][0][0], _mm_movelh_ps(g[0], g[1]));
  _mm_storeu_ps(&out.Row[2][1][0][0], _mm_movehl_ps(g[1], g[0]));
}

/** The differences of a cell on or next to a face of the domain (or of a volume whose x stride
 * is not 1): rare, so kept out of line. */
void
ComputeFaceCellDifferences(const VolumeView & v, const Cell & c, CellGradients & out);

/** The differences of cell c (Row and Base; not the matrix). */
inline __attribute__((always_inline)) void
ComputeCellDifferences(const VolumeView & v, const Cell & c, CellGradients & out)
{
  out.Base = c.Base;
  // 1 <= I <= Size - 3 on each axis, as one unsigned comparison each.
  if (v.HasInterior && static_cast<unsigned long>(c.I[0] - 1) <= v.InteriorSpan[0] &&
      static_cast<unsigned long>(c.I[1] - 1) <= v.InteriorSpan[1] &&
      static_cast<unsigned long>(c.I[2] - 1) <= v.InteriorSpan[2])
  {
    ComputeInteriorCellGradients(v.Data, c, out);
    return;
  }
  ComputeFaceCellDifferences(v, c, out);
}

/** The differences of cell c and the matrix of v. */
inline void
ComputeCellGradients(const VolumeView & v, const Cell & c, CellGradients & out)
{
  out.SetMatrix(v);
  ComputeCellDifferences(v, c, out);
}

/** Gradient (world units) at a sample of the cell whose differences are g: the differences
 * interpolated trilinearly, then mapped from index to world by the transpose of the world ->
 * index matrix. Computed only for the shaded samples that are not transparent (a few per ray
 * with early termination), so no gradient volume is kept in memory. */
inline void
InterpolateGradient(const Cell & c, const CellGradients & cg, float g[3])
{
  // Per axis a: the four rows along a blended with F[a], then the two along b1 = a+1 with F[b1],
  // then b2 = a+2 with F[b2] (mod 3). Axes 0 and 1 share their vectors (each lane has its own
  // weight) and the last blend runs for the three axes at once: the same products and sums for
  // every value as the blend written out per value.
  const __m128 f = _mm_setr_ps(c.F[0], c.F[1], c.F[2], 0.0f);
  auto blend = [](__m128 p, __m128 q, __m128 w) { return _mm_add_ps(p, _mm_mul_ps(w, _mm_sub_ps(q, p))); };
  // Row[a][q1] holds (q2 0: k0 k1) (q2 1: k0 k1).
  const __m128 a0 = _mm_loadu_ps(&cg.Row[0][0][0][0]), a1 = _mm_loadu_ps(&cg.Row[0][1][0][0]);
  const __m128 b0 = _mm_loadu_ps(&cg.Row[1][0][0][0]), b1 = _mm_loadu_ps(&cg.Row[1][1][0][0]);
  const __m128 c0 = _mm_loadu_ps(&cg.Row[2][0][0][0]), c1 = _mm_loadu_ps(&cg.Row[2][1][0][0]);
  // Axes 0 and 1 along themselves: lanes (axis 0, q2 0) (0, 1) (1, 0) (1, 1), for q1 = 0 and 1.
  const __m128 wSelf = _mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 1, 0, 0)); // F0 F0 F1 F1
  auto k0 = [](__m128 p, __m128 q) { return _mm_shuffle_ps(p, q, _MM_SHUFFLE(2, 0, 2, 0)); };
  auto k1 = [](__m128 p, __m128 q) { return _mm_shuffle_ps(p, q, _MM_SHUFFLE(3, 1, 3, 1)); };
  const __m128 low = blend(k0(a0, b0), k1(a0, b0), wSelf);
  const __m128 high = blend(k0(a1, b1), k1(a1, b1), wSelf);
  // ... and along b1 (q1): F1 for axis 0, F2 for axis 1.
  const __m128 s01 = blend(low, high, _mm_shuffle_ps(f, f, _MM_SHUFFLE(2, 2, 1, 1)));
  // Axis 2 along itself (rows 00 01 10 11), then along b1 = 0 (q1).
  const __m128 row2 = blend(k0(c0, c1), k1(c0, c1), _mm_shuffle_ps(f, f, _MM_SHUFFLE(2, 2, 2, 2)));
  const __m128 s2 = blend(row2, _mm_movehl_ps(row2, row2), _mm_shuffle_ps(f, f, _MM_SHUFFLE(0, 0, 0, 0)));
  // Along b2 (q2) for the three axes: weights F2 F0 F1.
  const __m128 even = _mm_shuffle_ps(s01, s2, _MM_SHUFFLE(0, 0, 2, 0)); // q2 = 0 of axes 0 1 2 2
  const __m128 odd = _mm_shuffle_ps(s01, s2, _MM_SHUFFLE(1, 1, 3, 1));  // q2 = 1
  const __m128 gi = blend(even, odd, _mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 1, 0, 2)));
  // g = M^T gi, column by column: (M[0][i] gi0 + M[1][i] gi1) + M[2][i] gi2.
  const __m128 m0 = _mm_load_ps(cg.M[0]), m1 = _mm_load_ps(cg.M[1]), m2 = _mm_load_ps(cg.M[2]);
  const __m128 g0 = _mm_shuffle_ps(gi, gi, _MM_SHUFFLE(0, 0, 0, 0));
  const __m128 g1 = _mm_shuffle_ps(gi, gi, _MM_SHUFFLE(1, 1, 1, 1));
  const __m128 g2 = _mm_shuffle_ps(gi, gi, _MM_SHUFFLE(2, 2, 2, 2));
  const __m128 out = _mm_add_ps(_mm_add_ps(_mm_mul_ps(m0, g0), _mm_mul_ps(m1, g1)), _mm_mul_ps(m2, g2));
  alignas(16) float o[4];
  _mm_store_ps(o, out);
  g[0] = o[0];
  g[1] = o[1];
  g[2] = o[2];
}

/** The gradient at a sample, reusing the cell's differences when the previous call was in the
 * same cell; `cache` holds v's matrix (CellGradients(v)). */
inline __attribute__((always_inline)) void
GradientAt(const VolumeView & v, const Cell & c, CellGradients & cache, float g[3])
{
  if (cache.Base != c.Base)
  {
    ComputeCellDifferences(v, c, cache);
  }
  InterpolateGradient(c, cache, g);
}

/** The gradient at a sample without a cache (computes the cell's differences afresh). */
inline void
GradientAt(const VolumeView & v, const Cell & c, float g[3])
{
  CellGradients cache(v);
  // Set before ComputeFaceCellDifferences writes it, out of the compiler's sight: no warning.
  std::fill(&cache.Row[0][0][0][0], &cache.Row[0][0][0][0] + 24, 0.0f);
  GradientAt(v, c, cache, g);
}

/** The squared flat-gradient threshold (FlatGradientThreshold) in both precisions.
 * \ingroup depvrRendering */
struct FlatGradient
{
  /** The threshold squared, double. */
  double Squared{ 0.0 };
  /** The threshold squared, float. */
  float SquaredF{ 0.0f };

  /** From the threshold (gradient magnitude, value units per mm; default 0). */
  explicit FlatGradient(double threshold = 0.0)
    : Squared(threshold * threshold)
    , SquaredF(static_cast<float>(threshold * threshold))
  {}
};

/** Phong with the light and the eye at the camera (direction of view `dir`), of the ambient,
 * diffuse and specular colours in lanes 0..2 of the vectors (lane 3 is read by nothing) and the
 * exponent that exponent() gives. Gradients up to `flat` have no normal. The colour in lanes 0..2,
 * 1 in lane 3 (Accumulator::AddRGB1). */
template <class Exponent>
inline __attribute__((always_inline)) __m128
PhongRGB1(const ClassificationTable & table, __m128 ambient, __m128 diffuseColor, __m128 specularColor,
          const Exponent & exponent, const float g[3], const float dir[3], const FlatGradient & flat)
{
  // Normal n = -g / |g|; light vector l = -dir: n . l = g . dir / |g|.
  const float m = std::max(std::abs(g[0]), std::max(std::abs(g[1]), std::abs(g[2])));
  float ndotl;
  bool lit;
  if (m >= 1e-9f && m <= 1e15f)
  {
    // |g|^2 between 1e-18 and 3e30: float holds it.
    const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    lit = len2 > flat.SquaredF;
    ndotl = lit ? (g[0] * dir[0] + g[1] * dir[1] + g[2] * dir[2]) / std::sqrt(len2) : 0.0f;
  }
  else
  {
    // In double: |g|^2 overflows float for gradients above ~1.8e19 per mm (large values or
    // fine spacing), which made every such sample unlit, and underflows it below ~1e-19 per
    // mm (values of 1e-12). Double holds the square of every float.
    const double gx = g[0], gy = g[1], gz = g[2];
    const double len2 = gx * gx + gy * gy + gz * gz;
    lit = len2 > flat.Squared && len2 > 0.0 && len2 < HUGE_VAL; // an overflowed gradient has no direction
    ndotl = lit ? static_cast<float>((gx * dir[0] + gy * dir[1] + gz * dir[2]) / std::sqrt(len2)) : 0.0f;
  }
  // The three channels at once (lane 3 is replaced by 1); MINPS(c, 1) is c < 1 ? c : 1 lane by
  // lane.
  const __m128 one = _mm_set1_ps(1.0f);
  __m128 c;
  if (!lit)
  {
    // No gradient, no normal: ambient plus the unlit diffuse colour, no highlight.
    c = _mm_min_ps(_mm_add_ps(ambient, diffuseColor), one);
  }
  else
  {
    const float diffuse = ndotl > 0.0f ? ndotl : 0.0f;
    // The half vector equals l when light and eye coincide.
    const float specular =
      diffuse > 0.0f ? table.Specular(diffuse, table.HasSpecularTable() ? 0.0f : exponent()) : 0.0f;
    const __m128 lambert = _mm_add_ps(ambient, _mm_mul_ps(diffuseColor, _mm_set1_ps(diffuse)));
    c = _mm_min_ps(_mm_add_ps(lambert, _mm_mul_ps(specularColor, _mm_set1_ps(specular))), one);
  }
  const __m128 high = _mm_unpackhi_ps(c, one);                 // c2 1 c3 1
  return _mm_shuffle_ps(c, high, _MM_SHUFFLE(1, 0, 1, 0)); // c0 c1 c2 1
}

/** PhongRGB1 of entry e (its colours read four floats at a time, within the entry). */
inline __attribute__((always_inline)) __m128
ShadeSampleRGB1(const ClassificationTable & table, const ClassificationTable::Entry & e, const float g[3],
                const float dir[3], const FlatGradient & flat)
{
  return PhongRGB1(table, _mm_loadu_ps(e.Ambient), _mm_loadu_ps(e.Diffuse), _mm_loadu_ps(e.Specular),
                   [&e]() { return e.Exponent; }, g, dir, flat);
}

/** PhongRGB1 of the table's entry at index + fraction, its colours interpolated straight from
 * the table (as EntryAt would, lane by lane). */
inline __attribute__((always_inline)) __m128
ShadeSampleRGB1At(const ClassificationTable & table, unsigned int index, float fraction, const float g[3],
                  const float dir[3], const FlatGradient & flat)
{
  using Entry = ClassificationTable::Entry;
  constexpr unsigned int ambient = offsetof(Entry, Ambient) / sizeof(float);
  constexpr unsigned int diffuse = offsetof(Entry, Diffuse) / sizeof(float);
  constexpr unsigned int specular = offsetof(Entry, Specular) / sizeof(float);
  static_assert(specular + 4 <= sizeof(Entry) / sizeof(float), "four floats from each colour stay in the entry");
  return PhongRGB1(table, table.EntryFloatsAt(index, fraction, ambient), table.EntryFloatsAt(index, fraction, diffuse),
                   table.EntryFloatsAt(index, fraction, specular),
                   [&]() { return table.ExponentAt(index, fraction); }, g, dir, flat);
}

/** ShadeSampleRGB1 into rgb[0..2]. */
inline void
ShadeSample(const ClassificationTable & table, const ClassificationTable::Entry & e, const float g[3],
            const float dir[3], const FlatGradient & flat, float rgb[3])
{
  alignas(16) float c[4];
  _mm_store_ps(c, ShadeSampleRGB1(table, e, g, dir, flat));
  rgb[0] = c[0];
  rgb[1] = c[1];
  rgb[2] = c[2];
}

} // namespace detail
} // namespace depvr

#endif
