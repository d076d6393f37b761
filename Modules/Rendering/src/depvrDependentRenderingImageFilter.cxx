#include "depvrDependentRenderingImageFilter.h"

#include "depvrEmptySpaceFootprint.h"
#include "depvrEmptySpaceGrid.h"
#include "depvrRayKernel.h"
#include "depvrVolumeStatistics.h"
#include "itkMultiThreaderBase.h"
#include <chrono>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace depvr
{
#define DEPVR_INLINE inline __attribute__((always_inline))

namespace
{
using namespace detail;

struct RenderContext
{
  VolumeView Reference;
  VolumeView Dependent;
  const ClassificationTable * ReferenceTable{ nullptr };
  const ClassificationTable * DependentTable{ nullptr };
  const EmptySpaceGrid * ReferenceGrid{ nullptr }; // nullptr: no skipping
  const EmptySpaceGrid * DependentGrid{ nullptr };
  const EmptySpaceGrid * PairGrid{ nullptr }; // SameGrid only: empty where both volumes are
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

/** Reference ray: returns the termination sample, or -1. Leaps over empty blocks when the
 * context has a grid: skipped samples have opacity 0, so the result is the same bit for bit. */
template <bool Color, bool Shade>
inline long
TraceReference(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], r.ReferenceExit);
    for (long k = std::max(r.SegmentFirst[g], r.ReferenceEntry); k <= end;)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      if (grid && grid->IsEmpty(cell))
      {
        k = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, k);
        continue;
      }
      if (!grid || grid->IsCellVisible(cell))
      {
        ++samples;
        if (ReferenceSample<Color, Shade>(c, r, k, cell, acc, gradients))
        {
          return k;
        }
      }
      ++k;
    }
  }
  return -1;
}

/** Dependent ray over samples [first, last]; returns true when it has become opaque. */
inline bool
TraceDependent(const RenderContext & c, const PixelRay & r, long first, long last, Accumulator & acc,
               uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.DependentGrid;
  Cell cell = CellOf(c.Dependent);
  const long end = std::min(last, r.DependentExit);
  for (long k = std::max(first, r.DependentEntry); k <= end;)
  {
    LocateSample(c.Dependent, r.DependentSamples, k, cell);
    if (grid && grid->IsEmpty(cell))
    {
      k = NextSampleAfterBlock(*grid, r.Dependent, cell, s.T0, s.InvStep, k);
      continue;
    }
    if (!grid || grid->IsCellVisible(cell))
    {
      ++samples;
      if (DependentSample(c, r, k, cell, acc))
      {
        return true;
      }
    }
    ++k;
  }
  return false;
}

/** Dependent ray over the samples of [first, last] that cutting keeps. */
inline void
TraceDependentSegments(const RenderContext & c, const PixelRay & r, long first, long last, Accumulator & acc,
                       uint64_t & samples)
{
  for (int g = 0; g < r.Segments; ++g)
  {
    const long a = std::max(first, r.SegmentFirst[g]);
    const long b = std::min(last, r.SegmentLast[g]);
    if (a <= b && TraceDependent(c, r, a, b, acc, samples))
    {
      return;
    }
  }
}

/** The first kept sample with reference opacity > 0 (the reference surface), or -1. */
inline long
FindSurface(const RenderContext & c, const PixelRay & r, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  Cell cell = CellOf(c.Reference);
  for (int g = 0; g < r.Segments; ++g)
  {
    for (long k = r.SegmentFirst[g]; k <= r.SegmentLast[g]; ++k)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      ++samples;
      unsigned int ti;
      float tf;
      const float value = Trilinear(c.Reference.Data, cell);
      if (SampleAlpha(*c.ReferenceTable, value, k != 0 && k != s.Last, s.Weight(k), ti, tf) > 0.0f)
      {
        return k;
      }
    }
  }
  return -1;
}

/** Finite trilinear dependent values over the kept samples of [first, last]. */
struct DependentStatistics
{
  long Count{ 0 };
  double Maximum{ -HUGE_VAL };
  double Sum{ 0.0 };
};

inline DependentStatistics
GatherDependent(const RenderContext & c, const PixelRay & r, long first, long last, uint64_t & samples)
{
  DependentStatistics st;
  Cell cell = CellOf(c.Dependent);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long a = std::max(first, r.SegmentFirst[g]);
    const long b = std::min(last, r.SegmentLast[g]);
    for (long k = a; k <= b; ++k)
    {
      LocateSample(c.Dependent, r.DependentSamples, k, cell);
      ++samples;
      const float value = Trilinear(c.Dependent.Data, cell);
      if (std::isfinite(value))
      {
        ++st.Count;
        st.Maximum = std::max(st.Maximum, static_cast<double>(value));
        st.Sum += value;
      }
    }
  }
  return st;
}

/** Data intermixing (Manssour et al. 2002): the reference ray's opacities with the dependent's
 * unshaded colour at each sample (its colour at the lowest value outside its domain or where it is
 * not finite); ends at the reference termination, which it returns (or -1). */
inline long
TraceIntermix(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  Cell cell = CellOf(c.Reference), depCell = CellOf(c.Dependent);
  for (int g = 0; g < r.Segments; ++g)
  {
    for (long k = r.SegmentFirst[g]; k <= r.SegmentLast[g];)
    {
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      if (grid && grid->IsEmpty(cell))
      {
        k = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, k);
        continue;
      }
      if (grid && !grid->IsCellVisible(cell))
      {
        ++k;
        continue;
      }
      ++samples;
      unsigned int ti;
      float tf;
      const float value = Trilinear(c.Reference.Data, cell);
      const float alpha = SampleAlpha(*c.ReferenceTable, value, k != 0 && k != s.Last, s.Weight(k), ti, tf);
      if (alpha > 0.0f)
      {
        float position = 0.0f;
        if (k >= r.DependentFirst && k <= r.DependentLast)
        {
          LocateSample(c.Dependent, r.DependentSamples, k, depCell);
          const float v = Trilinear(c.Dependent.Data, depCell);
          position = std::isfinite(v) ? c.DependentTable->Position(v) : 0.0f;
        }
        float e[4];
        c.DependentTable->UnshadedAt(position, e);
        acc.Add(alpha, e[1], e[2], e[3]);
        if (acc.A >= c.Threshold)
        {
          return k;
        }
      }
      ++k;
    }
  }
  return -1;
}

/** Composites sample k in each volume that samples it there, the reference first (its cell
 * refCell, the dependent's depCell); returns true when the reference ray has become opaque. The
 * sample tail of TraceBoth and TraceBothSameGridLoop. */
template <bool Color, bool Shade>
DEPVR_INLINE bool
CompositeBoth(const RenderContext & c, const PixelRay & r, long k, bool refSampled, const Cell & refCell,
              bool depSampled, const Cell & depCell, Accumulator & ref, Accumulator & dep, CellGradients & gradients,
              uint64_t & refSamples, uint64_t & depSamples, bool & dependentDone)
{
  if (refSampled)
  {
    ++refSamples;
    if (ReferenceSample<Color, Shade>(c, r, k, refCell, ref, gradients))
    {
      return true;
    }
  }
  if (depSampled)
  {
    ++depSamples;
    dependentDone = DependentSample(c, r, k, depCell, dep);
  }
  return false;
}

/** Both volumes on one traversal (thesis 5.1.1.2): returns the termination sample, or -1.
 * Each volume remembers until which sample it stays in an empty block (the ray is straight and
 * blocks are convex), so neither is located there again; the ray leaps where both are empty. */
template <bool Color, bool Shade>
inline long
TraceBoth(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep, uint64_t & refSamples,
          uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * depGrid = c.DependentGrid;
  bool dependentDone = false;
  long refEmptyUntil = 0; // samples before this index are in an empty reference block
  long depEmptyUntil = 0;
  Cell refCell = CellOf(c.Reference), depCell = CellOf(c.Dependent);
  CellGradients gradients(c.Reference);
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      const bool dependentActive = !dependentDone && k >= r.DependentFirst && k <= r.DependentLast;
      bool refEmpty = k < refEmptyUntil;
      bool refLocated = false;
      if (!refEmpty)
      {
        LocateSample(c.Reference, r.ReferenceSamples, k, refCell);
        refLocated = true;
        if (refGrid && refGrid->IsEmpty(refCell))
        {
          refEmpty = true;
          refEmptyUntil = NextSampleAfterBlock(*refGrid, r.Reference, refCell, s.T0, s.InvStep, k);
        }
      }
      bool depEmpty = !dependentActive || k < depEmptyUntil;
      if (!depEmpty)
      {
        if (c.SameGrid && refLocated)
        {
          depCell = refCell; // the same arithmetic on the same numbers: the same cell
        }
        else
        {
          LocateSample(c.Dependent, r.DependentSamples, k, depCell);
        }
        if (depGrid && depGrid->IsEmpty(depCell))
        {
          depEmpty = true;
          depEmptyUntil = NextSampleAfterBlock(*depGrid, r.Dependent, depCell, s.T0, s.InvStep, k);
        }
      }
      if (refEmpty && depEmpty)
      {
        // Leap to where either volume may have something again.
        long next = refEmptyUntil;
        if (dependentActive)
        {
          next = std::min(next, depEmptyUntil);
        }
        else if (!dependentDone && k < r.DependentFirst)
        {
          next = std::min(next, r.DependentFirst);
        }
        k = std::max(next, k + 1);
        continue;
      }
      if (CompositeBoth<Color, Shade>(c, r, k, !refEmpty && (!refGrid || refGrid->IsCellVisible(refCell)), refCell,
                                      !depEmpty && (!depGrid || depGrid->IsCellVisible(depCell)), depCell, ref, dep,
                                      gradients, refSamples, depSamples, dependentDone))
      {
        return k;
      }
      ++k;
    }
  }
  return -1;
}

/** TraceBoth for a dependent on the reference's voxel grid (PairGrid set, and so both volumes'
 * grids, all with one block layout): one cell per sample
 * serves both volumes, and while the dependent is active the ray leaps only where both are
 * empty, over the pair's grid; inside it each volume's own block flags say which one samples.
 * Half the leaps of TraceBoth and the same picture bit for bit: a sample in an empty block of a
 * volume has opacity 0 there, whichever way it is skipped. This is the loop, on the caller's
 * locals (TraceBothSameGrid). */
template <bool Color, bool Shade>
DEPVR_INLINE long
TraceBothSameGridLoop(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep,
                      uint64_t & refSamples, uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * depGrid = c.DependentGrid;
  const EmptySpaceGrid * pairGrid = c.PairGrid;
  bool dependentDone = false;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      const bool dependentActive = !dependentDone && k >= r.DependentFirst && k <= r.DependentLast;
      LocateSample(c.Reference, r.ReferenceSamples, k, cell);
      const std::size_t block = pairGrid->BlockOf(cell); // the same block in all three grids
      const EmptySpaceGrid * leap = dependentActive ? pairGrid : refGrid;
      if (leap->IsEmptyAt(block))
      {
        long next = NextSampleAfterBlock(*leap, r.Reference, cell, s.T0, s.InvStep, k);
        if (!dependentDone && k < r.DependentFirst)
        {
          next = std::min(next, r.DependentFirst);
        }
        k = std::max(next, k + 1);
        continue;
      }
      if (CompositeBoth<Color, Shade>(c, r, k, !refGrid->IsEmptyAt(block) && refGrid->IsCellVisible(cell), cell,
                                      dependentActive && !depGrid->IsEmptyAt(block) && depGrid->IsCellVisible(cell),
                                      cell, ref, dep, gradients, refSamples, depSamples, dependentDone))
      {
        return k;
      }
      ++k;
    }
  }
  return -1;
}

template <bool Color, bool Shade>
inline long
TraceBothSameGrid(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                  uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  // Locals, written back once: through the references every sample stored them to memory.
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothSameGridLoop<Color, Shade>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}

/** The lanes of a batch before the first (of n) whose block `leapEmpty` flags: the ray leaps
 * from there. laneFlags(l, block, base) is called for each lane before it, in order. */
template <class LaneFlags>
DEPVR_INLINE long
ScanLanes(const CellBatch & b, long n, const uint8_t * leapEmpty, const LaneFlags & laneFlags)
{
  for (long l = 0; l < n; ++l)
  {
    const std::size_t block = static_cast<std::size_t>(b.Block[l]);
    if (leapEmpty[block])
    {
      return l;
    }
    laneFlags(l, block, static_cast<unsigned long>(b.Base[l]));
  }
  return n;
}

/** ReferenceSampleOf for lane `lane` (sample k) of a batch: its value from the batch when the
 * batch interpolated the reference four wide, and its table entry too when `tabled` (the batch's
 * TableIndex[0]), else from its cell; the cell (in `cell`) is built only when the scalar
 * interpolation or shading asks for it. */
template <bool Color, bool Shade>
DEPVR_INLINE bool
BatchedReferenceSample(const RenderContext & c, const PixelRay & r, long k, const CellBatch & b, int lane, bool wide,
                       bool tabled, Cell & cell, Accumulator & acc, CellGradients & gradients)
{
  bool located = !wide;
  if (located)
  {
    b.CellAt(lane, cell);
  }
  auto getCell = [&]() -> const Cell & {
    if (!located)
    {
      b.CellAt(lane, cell);
      located = true;
    }
    return cell;
  };
  if (tabled)
  {
    if (!((b.Finite[0] >> lane) & 1u))
    {
      return false; // SampleAlpha's opacity 0
    }
    const unsigned int ti = static_cast<unsigned int>(b.TableIndex[0][lane]);
    const float tf = b.TableFraction[0][lane];
    const bool interior = k != 0 && k != r.Samples.Last;
    const float alpha = SampleAlphaAtIndex(*c.ReferenceTable, ti, tf, interior, r.Samples.Weight(k));
    return ReferenceSampleAt<Color, Shade>(c, getCell, alpha, ti, tf, acc, gradients);
  }
  const float value = wide ? b.Value[0][lane] : Trilinear(c.Reference.Data, cell);
  return ReferenceSampleOf<Color, Shade>(c, r, k, getCell, value, acc, gradients);
}

/** The loop of TraceReferenceBatched, on its caller's locals. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) DEPVR_INLINE long
TraceReferenceBatchedLoop(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * grid = c.ReferenceGrid;
  const unsigned long * blocks = grid->GetBlocksPerAxis();
  const uint8_t * empty = grid->GetEmptyFlags();
  const uint64_t * cells = grid->GetCellFlags();
  const BatchGrid batchGrid(c.Reference, blocks);
  const ClassificationTable & refTable = *c.ReferenceTable;
  const bool refPositions = refTable.HasFloatPositions();
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  CellBatch b;
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], r.ReferenceExit);
    for (long k = std::max(r.SegmentFirst[g], r.ReferenceEntry); k <= end;)
    {
      LocateBatch(batchGrid, r.ReferenceSamples.Origin, r.ReferenceSamples.Delta, k, b);
      const long n = std::min(4L, end - k + 1);
      unsigned int sampled = 0;
      const long lanes = ScanLanes(b, n, empty, [&](long l, std::size_t, unsigned long base) {
        sampled |= (EmptySpaceGrid::IsCellBitSet(cells, base) ? 1u : 0u) << l;
      });
      const bool wide = (sampled & (sampled - 1)) != 0;
      if (wide)
      {
        TrilinearBatch(c.Reference.Data, c.Reference.Next, b, 0);
        if (refPositions)
        {
          refTable.PositionsOf(b.Value[0], b.TableIndex[0], b.TableFraction[0], b.Finite[0]);
        }
      }
      for (unsigned int todo = sampled; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        const long kl = k + lane;
        ++samples;
        if (BatchedReferenceSample<Color, Shade>(c, r, kl, b, lane, wide, wide && refPositions, cell, acc,
                                                 gradients))
        {
          return kl;
        }
      }
      long next = k + lanes;
      if (lanes < n)
      {
        const long kl = k + lanes;
        b.CellAt(static_cast<int>(lanes), cell);
        next = NextSampleAfterBlock(*grid, r.Reference, cell, s.T0, s.InvStep, kl);
      }
      k = next;
    }
  }
  return -1;
}

/** TraceReference four samples at a time (AVX2), as TraceBothSameGridBatched: the same bits. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceReferenceBatched(const RenderContext & c, const PixelRay & r, Accumulator & accOut, uint64_t & samplesOut)
{
  Accumulator acc = accOut;
  uint64_t samples = 0;
  const long term = TraceReferenceBatchedLoop<Color, Shade>(c, r, acc, samples);
  accOut = acc;
  samplesOut += samples;
  return term;
}

/** The loop of TraceBothSameGridBatched, on its caller's locals. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) DEPVR_INLINE long
TraceBothSameGridBatchedLoop(const RenderContext & c, const PixelRay & r, Accumulator & ref, Accumulator & dep,
                             uint64_t & refSamples, uint64_t & depSamples)
{
  const SampleRange & s = r.Samples;
  const EmptySpaceGrid * refGrid = c.ReferenceGrid;
  const EmptySpaceGrid * pairGrid = c.PairGrid;
  const unsigned long * blocks = pairGrid->GetBlocksPerAxis();
  // The flags as raw arrays: through the grids they were loaded again for every lane.
  const uint8_t * refEmpty = refGrid->GetEmptyFlags();
  const uint8_t * pairEmpty = pairGrid->GetEmptyFlags();
  const uint64_t * refCells = refGrid->GetCellFlags();
  const uint64_t * depCells = c.DependentGrid->GetCellFlags();
  const BatchGrid batchGrid(c.Reference, blocks);
  // Where the tables compute positions in float, four wide lanes get them at once.
  const ClassificationTable & refTable = *c.ReferenceTable;
  const ClassificationTable & depTable = *c.DependentTable;
  const bool refPositions = refTable.HasFloatPositions();
  const bool depPositions = depTable.HasFloatPositions();
  // On one voxel grid the dependent's domain is the reference's (SetUpRay; the caller checks):
  // it is active at every sample until it is opaque.
  bool dependentDone = false;
  Cell cell = CellOf(c.Reference);
  CellGradients gradients(c.Reference);
  CellBatch b;
  const long entry = std::min(r.ReferenceEntry, r.DependentEntry);
  const long exit = std::max(r.ReferenceExit, r.DependentExit);
  for (int g = 0; g < r.Segments; ++g)
  {
    const long end = std::min(r.SegmentLast[g], exit);
    for (long k = std::max(r.SegmentFirst[g], entry); k <= end;)
    {
      // Samples k .. k+3 at once; lanes after a leap, the end or the termination are dropped
      // (lanes past the ray's end are clamped into the domain, so their reads stay inside).
      LocateBatch(batchGrid, r.ReferenceSamples.Origin, r.ReferenceSamples.Delta, k, b);
      const long n = std::min(4L, end - k + 1);
      // Which lanes sample which volume, up to the first lane in a block the ray leaps over.
      // (A cell's bit is clear in an empty block: no block flag to test.)
      unsigned int refLanes = 0, depLanes = 0;
      const long lanes =
        ScanLanes(b, n, dependentDone ? refEmpty : pairEmpty, [&](long l, std::size_t, unsigned long base) {
          refLanes |= (EmptySpaceGrid::IsCellBitSet(refCells, base) ? 1u : 0u) << l;
          depLanes |= (!dependentDone && EmptySpaceGrid::IsCellBitSet(depCells, base) ? 1u : 0u) << l;
        });
      // The reference four lanes wide where two or more lanes sample it, else lane by lane. The
      // dependent four wide wherever a lane samples it: a single lane's scalar interpolation and
      // cell cost about as much, and the branch on how many lanes there are was mispredicted.
      const bool refWide = (refLanes & (refLanes - 1)) != 0;
      const bool refTabled = refWide && refPositions;
      if (refWide)
      {
        TrilinearBatch(c.Reference.Data, c.Reference.Next, b, 0);
        if (refTabled)
        {
          refTable.PositionsOf(b.Value[0], b.TableIndex[0], b.TableFraction[0], b.Finite[0]);
        }
      }
      const bool depTabled = depLanes != 0 && depPositions;
      if (depLanes)
      {
        TrilinearBatch(c.Dependent.Data, c.Reference.Next, b, 1); // one grid: the reference's offsets
        if (depTabled)
        {
          depTable.PositionsOf(b.Value[1], b.TableIndex[1], b.TableFraction[1], b.Finite[1]);
        }
      }
      // The reference's lanes first, then the dependent's before the lane where the reference
      // turns opaque: the two accumulators are independent, so each gets the samples the
      // lane-by-lane order gives it, in that order, without a branch per lane on which volume
      // it samples.
      long term = -1;
      unsigned int depTodo = depLanes; // clear once the dependent is opaque (the scan above)
      for (unsigned int todo = refLanes; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        ++refSamples;
        const long kl = k + lane;
        if (BatchedReferenceSample<Color, Shade>(c, r, kl, b, lane, refWide, refTabled, cell, ref, gradients))
        {
          term = kl;
          depTodo &= (1u << lane) - 1u;
          break;
        }
      }
      for (unsigned int todo = depTodo; todo != 0; todo &= todo - 1)
      {
        const int lane = __builtin_ctz(todo);
        const long kl = k + lane;
        ++depSamples;
        if (depTabled)
        {
          // A value that is not finite is empty (DependentSampleOf).
          dependentDone = ((b.Finite[1] >> lane) & 1u)
                            ? DependentSampleAt(c, r, kl, static_cast<unsigned int>(b.TableIndex[1][lane]),
                                                b.TableFraction[1][lane], dep)
                            : dep.A >= c.Threshold;
        }
        else
        {
          dependentDone = DependentSampleOf(c, r, kl, b.Value[1][lane], dep);
        }
        if (dependentDone)
        {
          break;
        }
      }
      if (term >= 0)
      {
        return term;
      }
      long next = k + lanes;
      if (lanes < n)
      {
        // Lane `lanes` lies in a block the ray leaps over. Its leap follows the dependent's state
        // there, as the scalar loop's does; the pair's block being empty implies the reference's.
        const long kl = k + lanes;
        b.CellAt(static_cast<int>(lanes), cell);
        next = NextSampleAfterBlock(dependentDone ? *refGrid : *pairGrid, r.Reference, cell, s.T0, s.InvStep, kl);
      }
      k = next;
    }
  }
  return -1;
}

/** TraceBothSameGrid four samples at a time (AVX2): the samples' cells and both volumes'
 * values are computed four lanes wide, then the same samples as TraceBothSameGrid's are
 * composited in the same order with the same operations, so the picture is the same bit for bit
 * (its leaps may differ where the dependent turns opaque inside a batch, over samples of opacity 0
 * either way). RenderContext::Batched says when it applies. */
template <bool Color, bool Shade>
__attribute__((target("avx2"))) long
TraceBothSameGridBatched(const RenderContext & c, const PixelRay & r, Accumulator & refOut, Accumulator & depOut,
                         uint64_t & refSamplesOut, uint64_t & depSamplesOut)
{
  if (r.DependentFirst != 0 || r.DependentLast != r.Samples.Last)
  {
    // The loop takes the dependent's domain to be the reference's, as SetUpRay makes it on one
    // voxel grid; anything else gets the general loop.
    return TraceBothSameGrid<Color, Shade>(c, r, refOut, depOut, refSamplesOut, depSamplesOut);
  }
  Accumulator ref = refOut, dep = depOut;
  uint64_t refSamples = 0, depSamples = 0;
  const long term = TraceBothSameGridBatchedLoop<Color, Shade>(c, r, ref, dep, refSamples, depSamples);
  refOut = ref;
  depOut = dep;
  refSamplesOut += refSamples;
  depSamplesOut += depSamples;
  return term;
}

void
FillMatrix(VolumeView & view, const VolumeType * image, const itk::Matrix<double, 3, 3> & linear,
           const itk::Vector<double, 3> & offset)
{
  // idx = S^-1 D^-1 (linear * p + offset - origin)
  const auto & direction = image->GetDirection();
  const auto inverse = direction.GetInverse();
  const auto spacing = image->GetSpacing();
  const auto origin = image->GetOrigin();
  double sd[3][3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      sd[i][j] = inverse(i, j) / spacing[i];
    }
  }
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      double m = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        m += sd[i][k] * linear(k, j);
      }
      view.M[i][j] = m;
    }
    double o = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      o += sd[i][k] * (offset[k] - origin[k]);
    }
    view.O[i] = o;
  }
}

VolumeView
MakeView(const VolumeType * image)
{
  VolumeView view;
  const auto size = image->GetBufferedRegion().GetSize();
  view.Data = image->GetBufferPointer();
  for (int a = 0; a < 3; ++a)
  {
    view.Size[a] = static_cast<long>(size[a]);
  }
  view.Stride[0] = 1;
  view.Stride[1] = view.Size[0];
  view.Stride[2] = view.Size[0] * view.Size[1];
  view.Finish();
  itk::Matrix<double, 3, 3> identity;
  identity.SetIdentity();
  FillMatrix(view, image, identity, itk::Vector<double, 3>(0.0));
  return view;
}

/** The context shared by GenerateData and Pick: frame, step, views, tables and cutting. */
void
FillContext(RenderContext & c, const DependentRenderingImageFilter & f, const VolumeType * reference,
            const ClassificationTable * referenceTable, const VolumeType * dependent,
            const ClassificationTable * dependentTable)
{
  const CameraFrame & frame = f.GetCameraFrame();
  c.Frame = frame;
  for (int i = 0; i < 3; ++i)
  {
    c.Direction[i] = frame.Direction[i];
    c.DirectionF[i] = static_cast<float>(frame.Direction[i]);
  }
  c.Step = f.GetStep();
  c.InvStep = 1.0 / c.Step;
  c.Threshold = static_cast<float>(f.GetThreshold());
  c.Reference = MakeView(reference);
  c.ReferenceTable = referenceTable;
  const auto & clip = f.GetClipBox();
  const auto & cut = f.GetCutBox();
  c.HasCut = cut[0] <= cut[1] && cut[2] <= cut[3] && cut[4] <= cut[5];
  bool clipped = false;
  for (int a = 0; a < 6; ++a)
  {
    c.Clip[a] = clip[a];
    c.Cut[a] = cut[a];
    clipped = clipped || std::isfinite(clip[a]);
  }
  c.Cutting = clipped || c.HasCut;
  if (dependent)
  {
    c.Dependent = MakeView(dependent);
    if (f.GetTransform())
    {
      FillMatrix(c.Dependent, dependent, f.GetTransform()->GetMatrix(), f.GetTransform()->GetOffset());
    }
    c.DependentTable = dependentTable;
    // The comparison compositings look at the dependent's values, not only where it is opaque.
    c.HasDependent = dependentTable->IsAnywhereOpaque() ||
                     f.GetDependentCompositing() != DependentRenderingEnums::DependentCompositing::Over;
    // A PET resampled onto the MRI grid: the cell of a sample is the same in both volumes.
    c.SameGrid = true;
    for (int i = 0; i < 3; ++i)
    {
      c.SameGrid = c.SameGrid && c.Dependent.Size[i] == c.Reference.Size[i] && c.Dependent.O[i] == c.Reference.O[i];
      for (int j = 0; j < 3; ++j)
      {
        c.SameGrid = c.SameGrid && c.Dependent.M[i][j] == c.Reference.M[i][j];
      }
    }
  }
  const double zero[3] = { 0.0, 0.0, 0.0 };
  c.ReferenceDirection = ToIndexRay(c.Reference, zero, c.Direction);
  c.DependentDirection = ToIndexRay(c.Dependent, zero, c.Direction);
}

/** Number of samples from the surface on that the search depth admits: (k - k_s) * step < depth. */
long
SearchDepthSamples(double depth, double step)
{
  if (!(depth < HUGE_VAL))
  {
    return std::numeric_limits<long>::max() / 4;
  }
  const double n = std::ceil(depth / step - 1e-9);
  return n <= 0.0 ? 0 : static_cast<long>(std::min(n, 1e15));
}

/** The dependent samples a pixel's dependent image composites: the dependent domain, in front of
 * the termination in limited modes, within the search depth below the surface. */
void
VisibleDependentRange(const PixelRay & r, bool limited, long term, bool searchDepth, long surface,
                      long searchSamples, long & first, long & last)
{
  first = r.DependentFirst;
  last = r.DependentLast;
  if (limited && term >= 0)
  {
    last = std::min(last, term - 1);
  }
  if (searchDepth)
  {
    if (surface < 0)
    {
      last = first - 1;
      return;
    }
    first = std::max(first, surface);
    last = std::min(last, surface + searchSamples - 1);
  }
}

double
Milliseconds(std::chrono::steady_clock::time_point since)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}
} // namespace

std::string
ToString(DependentRenderingEnums::Mode mode)
{
  switch (mode)
  {
    case DependentRenderingEnums::Mode::Fused:
      return "fused";
    case DependentRenderingEnums::Mode::Reference:
      return "reference";
    case DependentRenderingEnums::Mode::Dependent:
      return "dependent";
    case DependentRenderingEnums::Mode::Independent:
      return "independent";
  }
  return "unknown";
}

std::string
ToString(DependentRenderingEnums::DepthLimit limit)
{
  return limit == DependentRenderingEnums::DepthLimit::SinglePass ? "single-pass" : "two-pass";
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::Mode mode)
{
  return os << ToString(mode);
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DepthLimit limit)
{
  return os << ToString(limit);
}

DependentRenderingEnums::Mode
ModeFromString(const std::string & name)
{
  for (auto m : { DependentRenderingEnums::Mode::Fused, DependentRenderingEnums::Mode::Reference,
                  DependentRenderingEnums::Mode::Dependent, DependentRenderingEnums::Mode::Independent })
  {
    if (ToString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument("unknown mode '" + name + "' (expected fused, reference, dependent or independent)");
}

std::string
ToString(DependentRenderingEnums::DependentCompositing compositing)
{
  switch (compositing)
  {
    case DependentRenderingEnums::DependentCompositing::Over:
      return "over";
    case DependentRenderingEnums::DependentCompositing::Intermix:
      return "intermix";
    case DependentRenderingEnums::DependentCompositing::Maximum:
      return "mip";
    case DependentRenderingEnums::DependentCompositing::Average:
      return "average";
  }
  return "unknown";
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DependentCompositing compositing)
{
  return os << ToString(compositing);
}

DependentRenderingEnums::DependentCompositing
DependentCompositingFromString(const std::string & name)
{
  using C = DependentRenderingEnums::DependentCompositing;
  for (auto m : { C::Over, C::Intermix, C::Maximum, C::Average })
  {
    if (ToString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument("unknown dependent compositing '" + name +
                              "' (expected over, intermix, mip or average)");
}

DependentRenderingEnums::DepthLimit
DepthLimitFromString(const std::string & name)
{
  if (name == "single-pass")
  {
    return DependentRenderingEnums::DepthLimit::SinglePass;
  }
  if (name == "two-pass")
  {
    return DependentRenderingEnums::DepthLimit::TwoPass;
  }
  throw std::invalid_argument("unknown depth-limit implementation '" + name + "' (expected single-pass or two-pass)");
}

DependentRenderingImageFilter::DependentRenderingImageFilter()
  : m_ClipBox{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL } }
  , m_CutBox{ { 1, 0, 1, 0, 1, 0 } }
  , m_SearchDepth(HUGE_VAL)
{
  m_Size.Fill(512);
  this->SetPrimaryInputName("ReferenceImage");
  this->AddOptionalInputName("DependentImage", 1);
  this->SetNumberOfRequiredOutputs(4);
  for (unsigned int i = 0; i < 4; ++i)
  {
    this->SetNthOutput(i, this->MakeOutput(i));
  }
}

void
DependentRenderingImageFilter::SetReferenceImage(const VolumeType * image)
{
  this->SetInput(image);
}

const VolumeType *
DependentRenderingImageFilter::GetReferenceImage() const
{
  return this->GetInput();
}

void
DependentRenderingImageFilter::SetDependentImage(const VolumeType * image)
{
  this->SetInput("DependentImage", const_cast<VolumeType *>(image));
}

const VolumeType *
DependentRenderingImageFilter::GetDependentImage() const
{
  return static_cast<const VolumeType *>(this->ProcessObject::GetInput("DependentImage"));
}

void
DependentRenderingImageFilter::SetTransform(const TransformType * transform)
{
  if (m_Transform != transform)
  {
    m_Transform = transform;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetClipBox(const BoxType & box)
{
  if (box != m_ClipBox)
  {
    m_ClipBox = box;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetCutBox(const BoxType & box)
{
  if (box != m_CutBox)
  {
    m_CutBox = box;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetPhong(const PhongParameters & phong)
{
  m_Phong = phong;
  this->Modified();
}

RGBAImageType *
DependentRenderingImageFilter::GetReferenceOutput()
{
  return dynamic_cast<RGBAImageType *>(this->ProcessObject::GetOutput(0));
}

RGBAImageType *
DependentRenderingImageFilter::GetDependentOutput()
{
  return dynamic_cast<RGBAImageType *>(this->ProcessObject::GetOutput(1));
}

FloatImageType *
DependentRenderingImageFilter::GetTerminationDepthOutput()
{
  return dynamic_cast<FloatImageType *>(this->ProcessObject::GetOutput(2));
}

PointImageType *
DependentRenderingImageFilter::GetTerminationPointOutput()
{
  return dynamic_cast<PointImageType *>(this->ProcessObject::GetOutput(3));
}

itk::DataObject::Pointer
DependentRenderingImageFilter::MakeOutput(DataObjectPointerArraySizeType idx)
{
  switch (idx)
  {
    case 2:
      return FloatImageType::New().GetPointer();
    case 3:
      return PointImageType::New().GetPointer();
    default:
      return RGBAImageType::New().GetPointer();
  }
}

itk::ModifiedTimeType
DependentRenderingImageFilter::GetMTime() const
{
  itk::ModifiedTimeType t = Superclass::GetMTime();
  auto consider = [&t](const itk::Object * o) {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  };
  consider(m_Camera);
  consider(m_ReferenceTransferFunction);
  consider(m_DependentTransferFunction);
  consider(m_Transform);
  return t;
}

std::vector<Vector3d>
DependentRenderingImageFilter::DomainCorners(const VolumeType * image)
{
  const auto region = image->GetLargestPossibleRegion();
  std::vector<Vector3d> corners;
  for (unsigned int c = 0; c < 8; ++c)
  {
    itk::ContinuousIndex<double, 3> index;
    for (unsigned int a = 0; a < 3; ++a)
    {
      const double first = static_cast<double>(region.GetIndex(a));
      index[a] = (c >> a) & 1u ? first + static_cast<double>(region.GetSize(a)) - 1.0 : first;
    }
    VolumeType::PointType p;
    image->TransformContinuousIndexToPhysicalPoint(index, p);
    corners.push_back({ { p[0], p[1], p[2] } });
  }
  return corners;
}

void
DependentRenderingImageFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!m_Camera)
  {
    itkExceptionMacro("no camera set");
  }
  if (!m_ReferenceTransferFunction)
  {
    itkExceptionMacro("no reference transfer function set");
  }
  if (!(m_Step > 0.0) || !std::isfinite(m_Step))
  {
    itkExceptionMacro("step must be a positive number of mm, got " << m_Step);
  }
  if (!(m_Threshold > 0.0 && m_Threshold <= 1.0))
  {
    itkExceptionMacro("threshold must be in (0, 1], got " << m_Threshold);
  }
  if (m_Size[0] == 0 || m_Size[1] == 0)
  {
    itkExceptionMacro("picture size must be at least 1x1");
  }
  if (std::isnan(m_SearchDepth) || m_SearchDepth < 0.0)
  {
    itkExceptionMacro("search depth must be a non-negative number of mm, got " << m_SearchDepth);
  }
  for (double b : m_ClipBox)
  {
    if (std::isnan(b))
    {
      itkExceptionMacro("clip box bounds must not be NaN");
    }
  }
  for (double b : m_CutBox)
  {
    if (std::isnan(b))
    {
      itkExceptionMacro("cut box bounds must not be NaN");
    }
  }
  if (m_Mode != ModeEnum::Reference)
  {
    if (!this->GetDependentImage())
    {
      itkExceptionMacro("mode " << m_Mode << " needs a dependent image");
    }
    if (!m_DependentTransferFunction)
    {
      itkExceptionMacro("mode " << m_Mode << " needs a dependent transfer function");
    }
  }
}

void
DependentRenderingImageFilter::GenerateOutputInformation()
{
  const VolumeType * reference = this->GetReferenceImage();
  if (!reference)
  {
    itkExceptionMacro("no reference image set");
  }
  if (m_Camera.IsNull())
  {
    itkExceptionMacro("no camera set");
  }
  try
  {
    m_Frame = m_Camera->ComputeFrame(DomainCorners(reference), static_cast<unsigned int>(m_Size[0]),
                                     static_cast<unsigned int>(m_Size[1]));
  }
  catch (const std::invalid_argument & e)
  {
    itkExceptionMacro(<< e.what());
  }
  itk::ImageRegion<2> region;
  region.SetSize(m_Size);
  const double spacing[2] = { m_Frame.PixelSpacing, m_Frame.PixelSpacing };
  for (unsigned int i = 0; i < 4; ++i)
  {
    auto * out = dynamic_cast<itk::ImageBase<2> *>(this->ProcessObject::GetOutput(i));
    out->SetLargestPossibleRegion(region);
    out->SetSpacing(spacing);
    itk::ImageBase<2>::PointType origin;
    origin.Fill(0.0);
    out->SetOrigin(origin);
    itk::ImageBase<2>::DirectionType direction;
    direction.SetIdentity();
    out->SetDirection(direction);
  }
}

void
DependentRenderingImageFilter::GenerateInputRequestedRegion()
{
  for (const auto & name : this->GetInputNames())
  {
    auto * input = dynamic_cast<VolumeType *>(this->ProcessObject::GetInput(name));
    if (input)
    {
      input->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

void
DependentRenderingImageFilter::EnlargeOutputRequestedRegion(itk::DataObject *)
{
  for (unsigned int i = 0; i < 4; ++i)
  {
    this->ProcessObject::GetOutput(i)->SetRequestedRegionToLargestPossibleRegion();
  }
}

detail::EmptySpaceGrid &
DependentRenderingImageFilter::UpdateGrid(GridCache & cache, const VolumeType * image)
{
  if (cache.Source != image || cache.Time != image->GetMTime() || !cache.Grid.IsBuilt())
  {
    cache.Grid.Build(MakeView(image));
    cache.Source = image;
    cache.Time = image->GetMTime();
  }
  return cache.Grid;
}

const ClassificationTable &
DependentRenderingImageFilter::UpdateTable(TableCache & cache, const TransferFunction & function)
{
  const bool same = cache.Function == &function && cache.Time == function.GetMTime() && cache.Step == m_Step &&
                    cache.Phong.Ambient == m_Phong.Ambient && cache.Phong.Diffuse == m_Phong.Diffuse &&
                    cache.Phong.Specular == m_Phong.Specular && cache.Phong.Exponent == m_Phong.Exponent;
  if (!same)
  {
    cache.Table.Build(function, m_Phong, m_Step);
    cache.Function = &function;
    cache.Time = function.GetMTime();
    cache.Step = m_Step;
    cache.Phong = m_Phong;
  }
  return cache.Table;
}

void
DependentRenderingImageFilter::GenerateData()
{
  const auto start = std::chrono::steady_clock::now();
  const VolumeType * reference = this->GetReferenceImage();
  const VolumeType * dependent = m_Mode == ModeEnum::Reference ? nullptr : this->GetDependentImage();

  RGBAImageType * refOut = this->GetReferenceOutput();
  RGBAImageType * depOut = this->GetDependentOutput();
  FloatImageType * depthOut = this->GetTerminationDepthOutput();
  PointImageType * pointOut = this->GetTerminationPointOutput();
  for (auto * out : { static_cast<itk::ImageBase<2> *>(refOut), static_cast<itk::ImageBase<2> *>(depOut),
                      static_cast<itk::ImageBase<2> *>(depthOut), static_cast<itk::ImageBase<2> *>(pointOut) })
  {
    out->SetBufferedRegion(out->GetRequestedRegion());
  }
  refOut->Allocate();
  depOut->Allocate();
  depthOut->Allocate();
  pointOut->Allocate();

  const bool color = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Reference || m_ReferenceColorRequired;
  const bool shade = color && m_Shading;

  const ClassificationTable & referenceTable = UpdateTable(m_ReferenceTable, *m_ReferenceTransferFunction);
  const ClassificationTable & dependentTable =
    dependent ? UpdateTable(m_DependentTable, *m_DependentTransferFunction) : m_DependentTable.Table;
  RenderContext c;
  FillContext(c, *this, reference, &referenceTable, dependent, &dependentTable);
  if (shade)
  {
    if (m_ReferenceFlat.Source != reference || m_ReferenceFlat.Time != reference->GetMTime())
    {
      m_ReferenceFlat.Threshold = FlatGradientThreshold(reference);
      m_ReferenceFlat.Source = reference;
      m_ReferenceFlat.Time = reference->GetMTime();
    }
    c.ReferenceFlat = FlatGradient(m_ReferenceFlat.Threshold);
  }
  const bool over = m_DependentCompositing == DependentCompositingEnum::Over;
  m_ReferenceEmptyFraction = 0.0;
  m_DependentEmptyFraction = 0.0;
  if (m_EmptySpaceSkipping)
  {
    detail::EmptySpaceGrid & grid = UpdateGrid(m_ReferenceGrid, reference);
    grid.Classify(referenceTable, c.Reference);
    m_ReferenceEmptyFraction = grid.EmptyFraction();
    // A grid without an empty block or a transparent cell only costs lookups.
    c.ReferenceGrid = m_ReferenceEmptyFraction > 0.0 || grid.HasTransparentCells() ? &grid : nullptr;
  }
  if (dependent)
  {
    if (m_EmptySpaceSkipping && c.HasDependent && over)
    {
      detail::EmptySpaceGrid & grid = UpdateGrid(m_DependentGrid, dependent);
      grid.Classify(dependentTable, c.Dependent);
      m_DependentEmptyFraction = grid.EmptyFraction();
      c.DependentGrid = m_DependentEmptyFraction > 0.0 || grid.HasTransparentCells() ? &grid : nullptr;
    }
    if (c.SameGrid && c.ReferenceGrid && c.DependentGrid)
    {
      m_PairGrid.Combine(*c.ReferenceGrid, *c.DependentGrid);
      c.PairGrid = m_PairGrid.EmptyFraction() > 0.0 ? &m_PairGrid : nullptr;
    }
  }
  m_ReferenceSamples = 0;
  m_DependentSamples = 0;

  const bool limited = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Dependent;
  const bool searchDepth = m_SearchDepth < HUGE_VAL;
  const long searchSamples = SearchDepthSamples(m_SearchDepth, m_Step);
  // The search depth and the comparison compositings need the whole reference ray first.
  const bool singlePass =
    limited && c.HasDependent && m_DepthLimit == DepthLimitEnum::SinglePass && over && !searchDepth;
  m_UsedSinglePass = singlePass;
  const bool vectorized = m_Vectorized && HasAVX2() && BatchLocatable(c.Reference);
  c.Batched = vectorized && singlePass && c.PairGrid;
  c.BatchedReference = vectorized && !singlePass && c.ReferenceGrid;
  m_UsedVectorized = c.Batched || c.BatchedReference;

  // Where each pixel's ray may first meet something: the view changes every frame, so these do.
  const bool parallel = this->GetMultiThreader()->GetMaximumNumberOfThreads() > 1;
  if (singlePass && c.PairGrid)
  {
    // The single pass on one voxel grid starts at the nearer of the two: the pair's footprint.
    m_ReferenceFootprint.Compute(*c.PairGrid, c.Reference, c.Frame, c.ReferenceGrid, c.DependentGrid,
                                 parallel, m_Vectorized);
    c.ReferenceFootprint = &m_ReferenceFootprint;
    c.DependentFootprint = &m_ReferenceFootprint;
  }
  else
  {
    if (c.ReferenceGrid)
    {
      m_ReferenceFootprint.Compute(*c.ReferenceGrid, c.Reference, c.Frame, c.ReferenceGrid, nullptr, parallel,
                                   m_Vectorized);
      c.ReferenceFootprint = &m_ReferenceFootprint;
    }
    if (c.DependentGrid && c.HasDependent)
    {
      m_DependentFootprint.Compute(*c.DependentGrid, c.Dependent, c.Frame, c.DependentGrid, nullptr, parallel,
                                   m_Vectorized);
      c.DependentFootprint = &m_DependentFootprint;
    }
  }
  m_PrecomputeMilliseconds = Milliseconds(start);
  const long width = static_cast<long>(m_Size[0]);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  itk::RGBAPixel<float> * refBuffer = refOut->GetBufferPointer();
  itk::RGBAPixel<float> * depBuffer = depOut->GetBufferPointer();
  float * depthBuffer = depthOut->GetBufferPointer();
  itk::Vector<float, 3> * pointBuffer = pointOut->GetBufferPointer();
  // The termination sample per pixel, handed from the reference pass to the dependent pass when
  // there is one (the single pass needs none: 8 bytes a pixel written for nothing).
  const bool dependentPassFollows = c.HasDependent && !singlePass;
  const std::size_t pixels = static_cast<std::size_t>(m_Size[0]) * m_Size[1];
  std::vector<long> termination(dependentPassFollows ? pixels : 0, -1);
  // The reference surface per pixel, only for the search depth.
  std::vector<long> surfaces(searchDepth ? pixels : 0, -1);

  auto store = [&](long at, const PixelRay & r, long term, const Accumulator & ref) {
    itk::RGBAPixel<float> & p = refBuffer[at];
    p[0] = ref.R;
    p[1] = ref.G;
    p[2] = ref.B;
    p[3] = ref.A;
    if (dependentPassFollows)
    {
      termination[at] = term;
    }
    if (term >= 0)
    {
      const double t = r.Samples.T0 + static_cast<double>(term) * r.Samples.Step;
      depthBuffer[at] = static_cast<float>(static_cast<double>(term) * r.Samples.Step);
      for (int i = 0; i < 3; ++i)
      {
        pointBuffer[at][i] = static_cast<float>(r.Origin[i] + t * c.Direction[i]);
      }
    }
    else
    {
      depthBuffer[at] = nan;
      pointBuffer[at].Fill(nan);
    }
  };
  auto storeDependent = [&](long at, const Accumulator & dep) {
    itk::RGBAPixel<float> & p = depBuffer[at];
    p[0] = dep.R;
    p[1] = dep.G;
    p[2] = dep.B;
    p[3] = dep.A;
  };

  // A pixel whose footprints say its ray meets no visible block gets what a ray missing the
  // domain gets, without setting the ray up: in the preview that is about half of them. The
  // search depth looks for a surface regardless of opacity, so it sets up every ray.
  const bool footprintsCoverPass =
    c.ReferenceFootprint && !searchDepth && (!singlePass || c.DependentFootprint);
  // The single pass on one voxel grid has one footprint for both: asked once.
  const bool secondFootprint = singlePass && c.DependentFootprint != c.ReferenceFootprint;
  auto meetsNothing = [&](unsigned int column, unsigned int row) {
    return footprintsCoverPass && !c.ReferenceFootprint->Meets(column, row) &&
           (!secondFootprint || !c.DependentFootprint->Meets(column, row));
  };
  const PixelRay missed{};
  auto referencePass = [&](const itk::ImageRegion<2> & region) {
    uint64_t samples = 0;
    uint64_t depSamples = 0;
    const long i0 = region.GetIndex(0), j0 = region.GetIndex(1);
    const long i1 = i0 + static_cast<long>(region.GetSize(0)), j1 = j0 + static_cast<long>(region.GetSize(1));
    for (long j = j0; j < j1; ++j)
    {
      for (long i = i0; i < i1; ++i)
      {
        const long at = j * width + i;
        if (meetsNothing(static_cast<unsigned int>(i), static_cast<unsigned int>(j)))
        {
          store(at, missed, -1, Accumulator());
          storeDependent(at, Accumulator());
          continue;
        }
        const PixelRay r = SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j));
        Accumulator ref;
        Accumulator dep;
        long term = -1;
        if (r.Hit)
        {
          if (singlePass)
          {
            if (c.Batched)
            {
              term = shade ? TraceBothSameGridBatched<true, true>(c, r, ref, dep, samples, depSamples)
                           : (color ? TraceBothSameGridBatched<true, false>(c, r, ref, dep, samples, depSamples)
                                    : TraceBothSameGridBatched<false, false>(c, r, ref, dep, samples, depSamples));
            }
            else if (c.PairGrid)
            {
              term = shade ? TraceBothSameGrid<true, true>(c, r, ref, dep, samples, depSamples)
                           : (color ? TraceBothSameGrid<true, false>(c, r, ref, dep, samples, depSamples)
                                    : TraceBothSameGrid<false, false>(c, r, ref, dep, samples, depSamples));
            }
            else
            {
              term = shade ? TraceBoth<true, true>(c, r, ref, dep, samples, depSamples)
                           : (color ? TraceBoth<true, false>(c, r, ref, dep, samples, depSamples)
                                    : TraceBoth<false, false>(c, r, ref, dep, samples, depSamples));
            }
          }
          else
          {
            if (c.BatchedReference)
            {
              term = shade ? TraceReferenceBatched<true, true>(c, r, ref, samples)
                           : (color ? TraceReferenceBatched<true, false>(c, r, ref, samples)
                                    : TraceReferenceBatched<false, false>(c, r, ref, samples));
            }
            else
            {
              term = shade ? TraceReference<true, true>(c, r, ref, samples)
                           : (color ? TraceReference<true, false>(c, r, ref, samples)
                                    : TraceReference<false, false>(c, r, ref, samples));
            }
          }
        }
        if (searchDepth && r.Hit)
        {
          surfaces[at] = FindSurface(c, r, samples);
        }
        store(at, r, term, ref);
        storeDependent(at, dep);
      }
    }
    m_ReferenceSamples += samples;
    m_DependentSamples += depSamples;
  };

  // As meetsNothing, for the dependent's own pass: "over" composites only visible blocks.
  const bool dependentOver = c.DependentFootprint && m_DependentCompositing == DependentCompositingEnum::Over;
  auto dependentPass = [&](const itk::ImageRegion<2> & region) {
    uint64_t samples = 0;
    const long i0 = region.GetIndex(0), j0 = region.GetIndex(1);
    const long i1 = i0 + static_cast<long>(region.GetSize(0)), j1 = j0 + static_cast<long>(region.GetSize(1));
    for (long j = j0; j < j1; ++j)
    {
      for (long i = i0; i < i1; ++i)
      {
        const long at = j * width + i;
        if (dependentOver && !c.DependentFootprint->Meets(static_cast<unsigned int>(i), static_cast<unsigned int>(j)))
        {
          storeDependent(at, Accumulator());
          continue;
        }
        const PixelRay r = SetUpRay(c, static_cast<unsigned int>(i), static_cast<unsigned int>(j));
        Accumulator dep;
        if (r.Hit)
        {
          long first, last;
          VisibleDependentRange(r, limited, termination[at], searchDepth, searchDepth ? surfaces[at] : -1,
                                searchSamples, first, last);
          switch (m_DependentCompositing)
          {
            case DependentCompositingEnum::Over:
              TraceDependentSegments(c, r, first, last, dep, samples);
              break;
            case DependentCompositingEnum::Intermix:
              TraceIntermix(c, r, dep, samples);
              break;
            case DependentCompositingEnum::Maximum:
            case DependentCompositingEnum::Average:
            {
              const DependentStatistics st = GatherDependent(c, r, first, last, samples);
              if (st.Count > 0)
              {
                const double v = m_DependentCompositing == DependentCompositingEnum::Maximum
                                   ? st.Maximum
                                   : st.Sum / static_cast<double>(st.Count);
                float e[4];
                dependentTable.UnshadedAt(dependentTable.Position(static_cast<float>(v)), e);
                dep.R = e[1];
                dep.G = e[2];
                dep.B = e[3];
                dep.A = 1.0f;
              }
              break;
            }
          }
        }
        storeDependent(at, dep);
      }
    }
    m_DependentSamples += samples;
  };

  const itk::ImageRegion<2> region = refOut->GetRequestedRegion();
  // The filter's work units, as ImageSource hands them to its threader: without this the passes
  // split the picture into the threader's default (8 pieces of rays of unequal length, so two
  // threads spent 4.5% of their time in a 512x512 frame's pass waiting).
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const auto startReference = std::chrono::steady_clock::now();
  this->GetMultiThreader()->ParallelizeImageRegion<2>(region, referencePass, this);
  m_ReferencePassMilliseconds = Milliseconds(startReference);
  m_DependentPassMilliseconds = 0.0;
  if (dependentPassFollows)
  {
    const auto startDependent = std::chrono::steady_clock::now();
    this->GetMultiThreader()->ParallelizeImageRegion<2>(region, dependentPass, this);
    m_DependentPassMilliseconds = Milliseconds(startDependent);
  }
}

DependentRenderingImageFilter::PickResult
DependentRenderingImageFilter::Pick(unsigned int column, unsigned int row)
{
  this->UpdateOutputInformation();
  this->VerifyPreconditions();
  if (column >= m_Size[0] || row >= m_Size[1])
  {
    itkExceptionMacro("pixel " << column << "," << row << " is outside the " << m_Size[0] << "x" << m_Size[1]
                               << " picture");
  }
  const VolumeType * reference = this->GetReferenceImage();
  const VolumeType * dependent = m_Mode == ModeEnum::Reference ? nullptr : this->GetDependentImage();
  ClassificationTable referenceTable, dependentTable;
  referenceTable.Build(*m_ReferenceTransferFunction, m_Phong, m_Step);
  if (dependent)
  {
    dependentTable.Build(*m_DependentTransferFunction, m_Phong, m_Step);
  }
  RenderContext c;
  FillContext(c, *this, reference, &referenceTable, dependent, &dependentTable);
  c.HasDependent = dependent != nullptr; // values are reported even where the dependent is transparent
  const PixelRay r = SetUpRay(c, column, row);
  PickResult result;
  if (!r.Hit)
  {
    return result;
  }
  result.Hit = true;
  uint64_t samples = 0;
  Accumulator acc;
  const long term = TraceReference<false, false>(c, r, acc, samples);
  result.SurfaceSample = FindSurface(c, r, samples);
  if (term >= 0)
  {
    result.Terminated = true;
    result.DepthMm = static_cast<double>(term) * r.Samples.Step;
    const double t = r.Samples.T0 + result.DepthMm;
    for (int i = 0; i < 3; ++i)
    {
      result.TerminationPoint[i] = r.Origin[i] + t * c.Direction[i];
    }
  }
  if (dependent)
  {
    const bool limited = m_Mode == ModeEnum::Fused || m_Mode == ModeEnum::Dependent;
    const bool searchDepth = m_SearchDepth < HUGE_VAL;
    long first, last;
    VisibleDependentRange(r, limited, term, searchDepth, result.SurfaceSample,
                          SearchDepthSamples(m_SearchDepth, m_Step), first, last);
    const DependentStatistics st = GatherDependent(c, r, first, last, samples);
    result.DependentCount = st.Count;
    if (st.Count > 0)
    {
      result.DependentMaximum = st.Maximum;
      result.DependentMean = st.Sum / static_cast<double>(st.Count);
    }
  }
  return result;
}

void
DependentRenderingImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << m_Size << '\n'
     << indent << "Step: " << m_Step << " mm\n"
     << indent << "Threshold: " << m_Threshold << '\n'
     << indent << "Shading: " << (m_Shading ? "on" : "off") << '\n'
     << indent << "Mode: " << m_Mode << '\n'
     << indent << "DepthLimit: " << m_DepthLimit << '\n'
     << indent << "EmptySpaceSkipping: " << (m_EmptySpaceSkipping ? "on" : "off") << '\n'
     << indent << "Vectorized: " << (m_Vectorized ? "on" : "off") << '\n'
     << indent << "SearchDepth: " << m_SearchDepth << " mm\n"
     << indent << "DependentCompositing: " << m_DependentCompositing << '\n';
}

} // namespace depvr
