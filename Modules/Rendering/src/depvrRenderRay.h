#ifndef depvrRenderRay_h
#define depvrRenderRay_h

// Private to the renderer (Modules/Rendering/src): the frame's context that every traversal
// reads, one pixel's ray through both volumes with its cutting, and the compositing of one sample
// of each volume. The traversals (depvrRayTraversals.h) are loops over these.

#include "depvrCamera.h"
#include "depvrEmptySpaceFootprint.h"
#include "depvrEmptySpaceGrid.h"
#include "depvrRayKernel.h"
#include <algorithm>
#include <cmath>

#define DEPVR_INLINE inline __attribute__((always_inline))

namespace depvr
{
namespace detail
{
struct RenderContext
{
  VolumeView Reference;
  VolumeView Dependent;
  const ClassificationTable * ReferenceTable{ nullptr };
  const ClassificationTable * DependentTable{ nullptr };
  const EmptySpaceGrid * ReferenceGrid{ nullptr }; // nullptr: no skipping
  const EmptySpaceGrid * DependentGrid{ nullptr };
  const EmptySpaceGrid * PairGrid{ nullptr }; // SameGrid or BatchedOwnGrid: empty where both volumes are
  // BatchedOwnGrid: the dependent's cells in the reference's layout (EmptySpaceGrid::MapFrom).
  const EmptySpaceGrid * DependentMappedGrid{ nullptr };
  // BatchedOwnGrid while DependentMappedGrid has no fine cells: the dependent's own grid, whose
  // cell bits the loop tests per lane instead.
  const EmptySpaceGrid * DependentOwnCells{ nullptr };
  // Per pixel, where its ray may first meet a visible block of each volume (nullptr: at t0).
  const EmptySpaceFootprint * ReferenceFootprint{ nullptr };
  const EmptySpaceFootprint * DependentFootprint{ nullptr };
  CameraFrame Frame;
  IndexRay ReferenceDirection{}; // B and InvB of every ray in the reference, A unused
  IndexRay DependentDirection{};
  double Direction[3]{ 0, 0, 1 };
  float DirectionF[3]{ 0, 0, 1 };
  FlatGradient ReferenceFlat; // gradients with no normal (FlatGradientThreshold of the reference)
  double Step{ 0.5 };
  double InvStep{ 2.0 }; // 1 / Step
  float Threshold{ 0.97f };
  bool HasDependent{ false };
  bool SameGrid{ false }; // the dependent's index map equals the reference's: one cell serves both
  bool Batched{ false };  // TraceBothSameGridBatched serves the single pass (AVX2, PairGrid set)
  bool BatchedOwnGrid{ false }; // TraceBothBatched serves the single pass (AVX2, each volume on its grid)
  bool BatchedReference{ false }; // TraceReferenceBatched serves the reference pass (AVX2, ReferenceGrid set)
  // Cutting (off by default: then every ray has the one segment [0, Last]).
  bool Cutting{ false };
  double Clip[6]{ -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL };
  double Cut[6]{ 1, 0, 1, 0, 1, 0 };
  bool HasCut{ false };
};

/** Parameter interval [t0, t1] of the ray o + t d inside an axis-aligned world box. */
inline bool
BoxInterval(const double box[6], const double o[3], const double d[3], double & t0, double & t1)
{
  t0 = -HUGE_VAL;
  t1 = HUGE_VAL;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = box[2 * a], hi = box[2 * a + 1];
    if (std::abs(d[a]) < 1e-300)
    {
      if (o[a] < lo || o[a] > hi)
      {
        return false;
      }
      continue;
    }
    double ta = (lo - o[a]) / d[a];
    double tb = (hi - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

/** Sample k of a ray at index position idx(t0 + k d) = (A + t0 B) + k (d B): still computed from
 * k (DESIGN.md: never by repeated addition), with the per-ray terms folded. */
struct SampleRay
{
  double Origin[3];
  double Delta[3];
};

inline SampleRay
MakeSampleRay(const IndexRay & r, const SampleRange & s)
{
  SampleRay q;
  for (int a = 0; a < 3; ++a)
  {
    q.Origin[a] = r.A[a] + s.T0 * r.B[a];
    q.Delta[a] = s.Step * r.B[a];
  }
  return q;
}

/** One pixel's ray in both volumes. */
struct PixelRay
{
  double Origin[3];
  IndexRay Reference;
  IndexRay Dependent;
  SampleRange Samples;
  SampleRay ReferenceSamples;
  SampleRay DependentSamples;
  long DependentFirst{ 0 }; // samples of the dependent domain: [DependentFirst, DependentLast]
  long DependentLast{ -1 };
  // Samples before these lie in empty blocks of the reference / the dependent (footprints).
  long ReferenceEntry{ 0 };
  long DependentEntry{ 0 };
  // Samples after these lie in empty blocks of the reference / the dependent (footprints).
  long ReferenceExit{ 0 };
  long DependentExit{ 0 };
  // The samples that cutting keeps: up to two runs [SegmentFirst[g], SegmentLast[g]].
  int Segments{ 0 };
  long SegmentFirst[2]{ 0, 0 };
  long SegmentLast[2]{ -1, -1 };
  bool Hit{ false };
};

/** Sample indices k with t_0 + k * step in [ta, tb] (up to a tolerance), clamped to [0, last]. */
inline void
SampleIndices(const SampleRange & s, double ta, double tb, long & first, long & last)
{
  // 1e-6 of a step: t_0 lies kFaceTolerance (in index units, so up to 1e-9 of a voxel in mm)
  // before the domain's face, and a box on that face must keep the sample there.
  const double f = std::max(0.0, Ceil((ta - s.T0) / s.Step - 1e-6));
  const double l = std::min(static_cast<double>(s.Last), Floor((tb - s.T0) / s.Step + 1e-6));
  first = f > static_cast<double>(s.Last) ? s.Last + 1 : static_cast<long>(f);
  last = l < 0.0 ? -1 : static_cast<long>(l);
}

/** The runs of samples that the clip box keeps and the cut box does not remove. */
inline void
CutRay(const RenderContext & c, PixelRay & r)
{
  r.Segments = 0;
  double ta, tb;
  if (!BoxInterval(c.Clip, r.Origin, c.Direction, ta, tb))
  {
    return;
  }
  long first, last;
  SampleIndices(r.Samples, ta, tb, first, last);
  if (first > last)
  {
    return;
  }
  long cutFirst = last + 1, cutLast = last; // empty
  double ua, ub;
  if (c.HasCut && BoxInterval(c.Cut, r.Origin, c.Direction, ua, ub))
  {
    SampleIndices(r.Samples, ua, ub, cutFirst, cutLast);
  }
  if (cutFirst > cutLast)
  {
    r.SegmentFirst[0] = first;
    r.SegmentLast[0] = last;
    r.Segments = 1;
    return;
  }
  if (first < cutFirst)
  {
    r.SegmentFirst[r.Segments] = first;
    r.SegmentLast[r.Segments] = std::min(last, cutFirst - 1);
    ++r.Segments;
  }
  if (last > cutLast)
  {
    r.SegmentFirst[r.Segments] = std::max(first, cutLast + 1);
    r.SegmentLast[r.Segments] = last;
    ++r.Segments;
  }
}

inline PixelRay
SetUpRay(const RenderContext & c, unsigned int column, unsigned int row)
{
  PixelRay r;
  const Vector3d o = c.Frame.RayOrigin(column, row);
  r.Origin[0] = o[0];
  r.Origin[1] = o[1];
  r.Origin[2] = o[2];
  r.Reference = ToIndexRay(c.Reference, r.Origin, c.ReferenceDirection);
  double t0, t1;
  if (!ClipToDomain(c.Reference, r.Reference, t0, t1))
  {
    return r;
  }
  r.Hit = true;
  r.Samples = MakeSampleRange(t0, t1, c.Step, c.InvStep);
  r.ReferenceExit = r.Samples.Last;
  r.DependentExit = r.Samples.Last;
  if (c.ReferenceFootprint)
  {
    r.ReferenceEntry = c.ReferenceFootprint->FirstSample(column, row, t0, r.Samples.InvStep, r.Samples.Last);
    r.ReferenceExit = c.ReferenceFootprint->LastSample(column, row, t0, r.Samples.InvStep, r.Samples.Last);
  }
  if (c.DependentFootprint && c.DependentFootprint == c.ReferenceFootprint)
  {
    r.DependentEntry = r.ReferenceEntry; // the pair's one footprint
    r.DependentExit = r.ReferenceExit;
  }
  else if (c.DependentFootprint)
  {
    r.DependentEntry = c.DependentFootprint->FirstSample(column, row, t0, r.Samples.InvStep, r.Samples.Last);
    r.DependentExit = c.DependentFootprint->LastSample(column, row, t0, r.Samples.InvStep, r.Samples.Last);
  }
  r.ReferenceSamples = MakeSampleRay(r.Reference, r.Samples);
  if (!c.Cutting)
  {
    r.Segments = 1;
    r.SegmentFirst[0] = 0;
    r.SegmentLast[0] = r.Samples.Last;
  }
  else
  {
    CutRay(c, r);
  }
  if (c.HasDependent && c.SameGrid)
  {
    // The same index map: the same ray, domain and samples as the reference's.
    r.Dependent = r.Reference;
    r.DependentSamples = r.ReferenceSamples;
    r.DependentFirst = 0;
    r.DependentLast = r.Samples.Last;
  }
  else if (c.HasDependent)
  {
    r.Dependent = ToIndexRay(c.Dependent, r.Origin, c.DependentDirection);
    r.DependentSamples = MakeSampleRay(r.Dependent, r.Samples);
    double d0, d1;
    if (ClipToDomain(c.Dependent, r.Dependent, d0, d1))
    {
      const double first = Ceil((d0 - t0) * r.Samples.InvStep - 1e-9);
      const double last = Floor((d1 - t0) * r.Samples.InvStep + 1e-9);
      r.DependentFirst = static_cast<long>(std::max(0.0, first));
      r.DependentLast = static_cast<long>(std::min(static_cast<double>(r.Samples.Last), last));
    }
  }
  return r;
}

DEPVR_INLINE void
LocateSample(const VolumeView & v, const SampleRay & ray, long k, Cell & cell)
{
  const double kd = static_cast<double>(k);
  const double idx[3] = { ray.Origin[0] + kd * ray.Delta[0], ray.Origin[1] + kd * ray.Delta[1],
                          ray.Origin[2] + kd * ray.Delta[2] };
  LocateCellIndex(v, idx, cell); // the cell's offsets are v's (CellOf)
}

/** Composites a reference sample of opacity `alpha` at table entry ti + tf; returns true
 * when the ray has become opaque. getCell() gives the sample's cell, asked for only by shading. */
template <bool Color, bool Shade, class GetCell>
DEPVR_INLINE bool
ReferenceSampleAt(const RenderContext & c, const GetCell & getCell, float alpha, unsigned int ti, float tf,
                  Accumulator & acc, CellGradients & gradients)
{
  if (!(alpha > 0.0f))
  {
    return false;
  }
  if (!Color)
  {
    acc.Add(alpha, 0.0f, 0.0f, 0.0f);
  }
  else
  {
    if (Shade)
    {
      float g[3];
      GradientAt(c.Reference, getCell(), gradients, g);
      acc.AddRGB1(alpha, ShadeSampleRGB1At(*c.ReferenceTable, ti, tf, g, c.DirectionF, c.ReferenceFlat));
    }
    else
    {
      ClassificationTable::Entry e;
      c.ReferenceTable->EntryAt(ti, tf, e);
      acc.Add(alpha, e.Color[0], e.Color[1], e.Color[2]);
    }
  }
  return acc.A >= c.Threshold;
}

/** Composites reference sample k of the given interpolated value; returns true when the ray
 * has become opaque. */
template <bool Color, bool Shade, class GetCell>
DEPVR_INLINE bool
ReferenceSampleOf(const RenderContext & c, const PixelRay & r, long k, const GetCell & getCell, float value,
                  Accumulator & acc, CellGradients & gradients)
{
  const SampleRange & s = r.Samples;
  unsigned int ti;
  float tf;
  const bool interior = k != 0 && k != s.Last;
  const float alpha = SampleAlpha(*c.ReferenceTable, value, interior, s.Weight(k), ti, tf);
  return ReferenceSampleAt<Color, Shade>(c, getCell, alpha, ti, tf, acc, gradients);
}

/** Composites reference sample k (in cell); returns true when the ray has become opaque. */
template <bool Color, bool Shade>
DEPVR_INLINE bool
ReferenceSample(const RenderContext & c, const PixelRay & r, long k, const Cell & cell, Accumulator & acc,
                CellGradients & gradients)
{
  return ReferenceSampleOf<Color, Shade>(
    c, r, k, [&cell]() -> const Cell & { return cell; }, Trilinear(c.Reference.Data, cell), acc, gradients);
}

/** Composites dependent sample k of a finite value at table entry ti + tf; returns true when
 * the dependent ray is opaque. */
DEPVR_INLINE bool
DependentSampleAt(const RenderContext & c, const PixelRay & r, long k, unsigned int ti, float tf, Accumulator & acc)
{
  const SampleRange & s = r.Samples;
  const ClassificationTable & table = *c.DependentTable;
  const __m128 e = table.UnshadedAtIndex(ti, tf); // step opacity, r, g, b
  float alpha = _mm_cvtss_f32(e);
  if (k == 0 || k == s.Last)
  {
    alpha = SampleAlphaAtIndex(table, ti, tf, false, s.Weight(k));
  }
  // With finite colours a sample of opacity 0 is composited too, which changes no bit (the
  // table's HasFiniteColors): a branch on the opacity, which ends the chain from the voxels, was
  // mispredicted for about one sample in eight.
  if (table.HasFiniteColors() || alpha > 0.0f)
  {
    const __m128 high = _mm_unpackhi_ps(e, _mm_set1_ps(1.0f));          // g 1 b 1
    acc.AddRGB1(alpha, _mm_shuffle_ps(e, high, _MM_SHUFFLE(1, 2, 2, 1))); // r g b 1
  }
  return acc.A >= c.Threshold;
}

/** Composites dependent sample k of the given interpolated value; returns true when the
 * dependent ray is opaque. */
DEPVR_INLINE bool
DependentSampleOf(const RenderContext & c, const PixelRay & r, long k, float value, Accumulator & acc)
{
  if (!std::isfinite(value))
  {
    return acc.A >= c.Threshold; // NaN and +-Inf voxels are empty, as in SampleAlpha
  }
  unsigned int ti;
  float tf;
  c.DependentTable->IndexAt(c.DependentTable->Position(value), ti, tf);
  return DependentSampleAt(c, r, k, ti, tf, acc);
}

/** Composites dependent sample k (in cell); returns true when the dependent ray is opaque. */
DEPVR_INLINE bool
DependentSample(const RenderContext & c, const PixelRay & r, long k, const Cell & cell, Accumulator & acc)
{
  return DependentSampleOf(c, r, k, Trilinear(c.Dependent.Data, cell), acc);
}

} // namespace detail
} // namespace depvr

#endif
