#ifndef depvrRayTraversals_h
#define depvrRayTraversals_h

// Private to the renderer: the traversals of one pixel's ray (loops over the samples of
// depvrRenderRay.h), as GenerateData and Pick call them. `color` and `shade` choose the
// reference's compositing (opacity only, colour, Phong-shaded colour; shade implies color). Those
// that trace the reference return its termination sample, or -1.
//   depvrSinglePassTraversal.cxx    both volumes on one traversal (the default for a pair)
//   depvrBatchedTraversal.cxx       the same on one voxel grid or on two, and the reference
//                                   alone, four samples at a time (AVX2)
//   depvrTwoPassTraversal.cxx       the reference pass, the dependent pass, the search depth
//   depvrComparisonCompositing.cxx  intermix, MIP and average

#include "depvrRenderRay.h"
#include <cstdint>

namespace depvr
{
namespace detail
{
/** The reference ray alone, sample by sample (the two-pass traversal's first pass, pick). */
long
TraceReferenceRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & acc,
                  uint64_t & samples);

/** TraceReferenceRay four samples at a time (AVX2; RenderContext::BatchedReference): the same bits. */
long
TraceReferenceRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & acc,
                         uint64_t & samples);

/** Both volumes on one traversal, each on its own grid. */
long
TraceBothRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
             Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples);

/** Both volumes on one traversal, the dependent on the reference's voxel grid (PairGrid set). */
long
TraceBothSameGridRay(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
                     Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples);

/** TraceBothSameGridRay four samples at a time (AVX2; RenderContext::Batched): the same bits. */
long
TraceBothSameGridRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade,
                            Accumulator & ref, Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples);

/** TraceBothRay four samples at a time, each volume on its own grid (AVX2;
 * RenderContext::BatchedOwnGrid): the same bits. */
long
TraceBothRayBatched(const RenderContext & c, const PixelRay & r, bool color, bool shade, Accumulator & ref,
                    Accumulator & dep, uint64_t & refSamples, uint64_t & depSamples);

/** Dependent ray over the samples of [first, last] that cutting keeps (the dependent pass). */
void
TraceDependentSegments(const RenderContext & c, const PixelRay & r, long first, long last, Accumulator & acc,
                       uint64_t & samples);

/** The first kept sample with reference opacity > 0 (the reference surface), or -1. */
long
FindSurface(const RenderContext & c, const PixelRay & r, uint64_t & samples);

/** Number of samples from the surface on that the search depth admits: (k - k_s) * step < depth. */
long
SearchDepthSamples(double depth, double step);

/** The dependent samples a pixel's dependent image composites: the dependent domain, in front of
 * the termination in limited modes, within the search depth below the surface. */
void
VisibleDependentRange(const PixelRay & r, bool limited, long term, bool searchDepth, long surface,
                      long searchSamples, long & first, long & last);

/** Finite trilinear dependent values over the kept samples of [first, last]. */
struct DependentStatistics
{
  long Count{ 0 };
  double Maximum{ -HUGE_VAL };
  double Sum{ 0.0 };
};

/** The statistics behind MIP, average and pick. */
DependentStatistics
GatherDependent(const RenderContext & c, const PixelRay & r, long first, long last, uint64_t & samples);

/** Data intermixing (Manssour et al. 2002): the reference ray's opacities with the dependent's
 * unshaded colour at each sample; returns the reference termination, or -1. */
long
TraceIntermix(const RenderContext & c, const PixelRay & r, Accumulator & acc, uint64_t & samples);
} // namespace detail
} // namespace depvr

#endif
