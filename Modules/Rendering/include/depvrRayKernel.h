#ifndef depvrRayKernel_h
#define depvrRayKernel_h

#include "depvrClassificationTable.h"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <xmmintrin.h>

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
 * map idx = M * p + O. No virtual calls, no allocation. */
struct VolumeView
{
  const float * Data{ nullptr };
  long Size[3]{ 0, 0, 0 };
  long Stride[3]{ 0, 0, 0 };
  long Hi[3]{ 0, 0, 0 };   // last cell index per axis: Size - 2, or 0 on axes of one voxel
  long Next[3]{ 0, 0, 0 }; // offset to the next voxel per axis: Stride, or 0 on axes of one voxel

  /** Fills Hi and Next from Size and Stride. */
  void
  Finish()
  {
    for (int a = 0; a < 3; ++a)
    {
      Hi[a] = Size[a] > 1 ? Size[a] - 2 : 0;
      Next[a] = Size[a] > 1 ? Stride[a] : 0;
    }
  }
  double M[3][3]{ { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  double O[3]{ 0, 0, 0 };
};

/** The 8-voxel cell around a continuous index, clamped so the domain's faces are sampled. */
struct Cell
{
  long Base;
  long I[3]; // index of the cell's first voxel per axis
  long D[3]; // offsets to the next voxel per axis (0 on axes of one voxel)
  float F[3];
};

/** Index-space tolerance for rays that lie on a face of the domain. */
constexpr double kFaceTolerance = 1e-9;

/** The cell of a continuous index. Positions lie inside the domain up to kFaceTolerance, so
 * the weight x - i stays in [0, 1] up to that tolerance and needs no clamp. */
inline void
LocateCell(const VolumeView & v, const double idx[3], Cell & c)
{
  long base = 0;
  for (int a = 0; a < 3; ++a)
  {
    const double x = idx[a];
    long i = static_cast<long>(x); // x >= -tolerance, so truncation is floor or 0
    i = i < 0 ? 0 : i;
    i = i > v.Hi[a] ? v.Hi[a] : i;
    c.F[a] = static_cast<float>(x - static_cast<double>(i));
    c.D[a] = v.Next[a];
    c.I[a] = i;
    base += i * v.Stride[a];
  }
  c.Base = base;
}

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

/** The ray p(t) = P + t * D in a volume's index space: idx(t) = A + t * B. */
struct IndexRay
{
  double A[3];
  double B[3];
  double InvB[3]; // 1 / B, or 0 where B is 0: leaps multiply instead of dividing
};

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
 * stands for: Step inside, half a step plus the remainder at the domain's ends. */
struct SampleRange
{
  double T0;
  double Step;
  double InvStep;
  long Last;           // index of the last sample
  double FirstWeight;  // path (mm) of sample 0
  double LastWeight;   // path (mm) of sample Last (when Last > 0)

  double
  Weight(long k) const
  {
    return k == 0 ? FirstWeight : (k == Last ? LastWeight : Step);
  }
};

inline SampleRange
MakeSampleRange(double t0, double t1, double step)
{
  SampleRange s;
  s.T0 = t0;
  s.Step = step;
  s.InvStep = 1.0 / step;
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

/** Front-to-back "over" accumulation of premultiplied colour. */
struct Accumulator
{
  float R{ 0 }, G{ 0 }, B{ 0 }, A{ 0 };

  void
  Add(float alpha, float r, float g, float b)
  {
    const float w = (1.0f - A) * alpha;
    R += w * r;
    G += w * g;
    B += w * b;
    A += w;
  }
};

/** Opacity of a sample: the table's step opacity inside, the exact correction at the ends. */
inline float
SampleAlpha(const ClassificationTable & table, float value, bool interior, double weight, unsigned int & index,
            float & fraction)
{
  if (!std::isfinite(value))
  {
    // NaN and +-Inf voxels are empty (README): any sample whose trilinear stencil meets one.
    index = 0;
    fraction = 0.0f;
    return 0.0f;
  }
  const float position = table.Position(value);
  const float alphaStep = table.AlphaStepAt(position, index, fraction);
  if (interior)
  {
    return alphaStep;
  }
  ClassificationTable::Entry e;
  table.EntryAt(index, fraction, e);
  return static_cast<float>(ClassificationTable::CorrectOpacity(e.AlphaPerMm, weight));
}

/** The central differences at a cell's eight voxels along each axis (one-sided on the domain's
 * faces, 0 along axes of one voxel): Row[a][q1][q2][0..1] is the derivative along axis a at the
 * two voxels of the row across the other axes b1 = a+1, b2 = a+2 (mod 3). They depend on the
 * cell only, so consecutive samples in one cell (about half of them at half-voxel steps) share
 * them. */
struct CellGradients
{
  long Base{ -1 }; // the cell these belong to (-1: none yet)
  float Row[3][2][2][2];
  float M[3][3]; // the volume's world -> index matrix in float, for the per-sample product
};

/** The differences of a cell at least one voxel away from every face (all of them central):
 * the rows along x are four adjacent voxels and the rows along y and z pairs of adjacent
 * voxels, so it takes 20 vector loads instead of 48 scalar ones, and each subtraction and
 * halving runs four lanes wide. The same operations on the same numbers as the scalar loop. */
inline void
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

inline void
ComputeCellGradients(const VolumeView & v, const Cell & c, CellGradients & out)
{
  const float * d = v.Data;
  out.Base = c.Base;
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      out.M[i][j] = static_cast<float>(v.M[i][j]);
    }
  }
  if (c.I[0] >= 1 && c.I[0] + 3 <= v.Size[0] && c.I[1] >= 1 && c.I[1] + 3 <= v.Size[1] && c.I[2] >= 1 &&
      c.I[2] + 3 <= v.Size[2] && v.Stride[0] == 1)
  {
    ComputeInteriorCellGradients(d, c, out);
    return;
  }
  for (int a = 0; a < 3; ++a)
  {
    const long n = v.Size[a];
    if (n < 2)
    {
      for (int q = 0; q < 8; ++q)
      {
        (&out.Row[a][0][0][0])[q] = 0.0f;
      }
      continue;
    }
    const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
    const long i0 = c.I[a];
    const long i1 = i0 + 1;
    const long im = i0 > 0 ? i0 - 1 : i0;
    const long i2 = i1 < n - 1 ? i1 + 1 : i1;
    // 1 / (i1 - im) and 1 / (i2 - i0): exactly 0.5 inside, 1 on a face.
    const float inv0 = i0 > 0 ? 0.5f : 1.0f;
    const float inv1 = i1 < n - 1 ? 0.5f : 1.0f;
    const long s = v.Stride[a];
    const long base = c.Base - i0 * s; // the row's voxel at index 0 along axis a
    for (int q1 = 0; q1 < 2; ++q1)
    {
      for (int q2 = 0; q2 < 2; ++q2)
      {
        const long at = base + (q1 ? c.D[b1] : 0) + (q2 ? c.D[b2] : 0);
        const float dm = d[at + im * s], d0 = d[at + i0 * s], d1 = d[at + i1 * s], d2 = d[at + i2 * s];
        out.Row[a][q1][q2][0] = (d1 - dm) * inv0;
        out.Row[a][q1][q2][1] = (d2 - d0) * inv1;
      }
    }
  }
}

/** Gradient (world units) at a sample of the cell whose differences are g: the differences
 * interpolated trilinearly, then mapped from index to world by the transpose of the world ->
 * index matrix. Computed only for the shaded samples that are not transparent (a few per ray
 * with early termination), so no gradient volume is kept in memory. */
inline void
InterpolateGradient(const Cell & c, const CellGradients & cg, float g[3])
{
  float gi[3];
  for (int a = 0; a < 3; ++a)
  {
    const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
    float row[2][2];
    for (int q1 = 0; q1 < 2; ++q1)
    {
      for (int q2 = 0; q2 < 2; ++q2)
      {
        const float g0 = cg.Row[a][q1][q2][0];
        const float g1 = cg.Row[a][q1][q2][1];
        row[q1][q2] = g0 + c.F[a] * (g1 - g0);
      }
    }
    const float r0 = row[0][0] + c.F[b1] * (row[1][0] - row[0][0]);
    const float r1 = row[0][1] + c.F[b1] * (row[1][1] - row[0][1]);
    gi[a] = r0 + c.F[b2] * (r1 - r0);
  }
  for (int i = 0; i < 3; ++i)
  {
    g[i] = cg.M[0][i] * gi[0] + cg.M[1][i] * gi[1] + cg.M[2][i] * gi[2];
  }
}

/** The gradient at a sample, reusing the cell's differences when the previous call was in the
 * same cell. */
inline void
GradientAt(const VolumeView & v, const Cell & c, CellGradients & cache, float g[3])
{
  if (cache.Base != c.Base)
  {
    ComputeCellGradients(v, c, cache);
  }
  InterpolateGradient(c, cache, g);
}

inline void
GradientAt(const VolumeView & v, const Cell & c, float g[3])
{
  CellGradients cache;
  GradientAt(v, c, cache, g);
}

/** The squared flat-gradient threshold (FlatGradientThreshold) in both precisions. */
struct FlatGradient
{
  double Squared{ 0.0 };
  float SquaredF{ 0.0f };

  explicit FlatGradient(double threshold = 0.0)
    : Squared(threshold * threshold)
    , SquaredF(static_cast<float>(threshold * threshold))
  {}
};

/** Phong with the light and the eye at the camera (direction of view `dir`). Gradients up to
 * `flat` have no normal. */
inline void
ShadeSample(const ClassificationTable & table, const ClassificationTable::Entry & e, const float g[3],
            const float dir[3], const FlatGradient & flat, float rgb[3])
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
  if (!lit)
  {
    // No gradient, no normal: ambient plus the unlit diffuse colour, no highlight.
    for (int k = 0; k < 3; ++k)
    {
      rgb[k] = std::min(1.0f, e.Ambient[k] + e.Diffuse[k]);
    }
    return;
  }
  const float diffuse = ndotl > 0.0f ? ndotl : 0.0f;
  // The half vector equals l when light and eye coincide.
  const float specular = diffuse > 0.0f ? table.Specular(diffuse, e.Exponent) : 0.0f;
  for (int k = 0; k < 3; ++k)
  {
    const float c = e.Ambient[k] + e.Diffuse[k] * diffuse + e.Specular[k] * specular;
    rgb[k] = c < 1.0f ? c : 1.0f;
  }
}

} // namespace detail
} // namespace depvr

#endif
