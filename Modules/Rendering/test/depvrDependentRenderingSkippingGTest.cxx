#include "depvrDependentRenderingImageFilter.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrPotsPhantom.h"
#include "depvrRayKernel.h"
#include "depvrReferenceRenderer.h"
#include "depvrTestVolumes.h"
#include "itkEuler3DTransform.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMultiThreaderBase.h"
#include "gtest/gtest.h"
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

using namespace depvr;
using Filter = DependentRenderingImageFilter;
using Mode = DependentRenderingEnums::Mode;
using DepthLimit = DependentRenderingEnums::DepthLimit;
using namespace depvr::testing;


// Empty-space skipping, the four-sample batches, the per-frame footprints and the filter's caches
// across frames: each changes which samples are computed, never a bit of the picture.
namespace
{
/** The three outputs of two renders of one scene bit for bit: the scalar loop against a path
 * that must change no bit (skipping, batches). */
void
ExpectSameOutputs(Filter * a, Filter * b, const ::testing::Message & where)
{
  EXPECT_TRUE(SameBits(a->GetReferenceOutput(), b->GetReferenceOutput())) << where;
  EXPECT_TRUE(SameBits(a->GetDependentOutput(), b->GetDependentOutput())) << where;
  EXPECT_TRUE(SameBits(a->GetTerminationDepthOutput(), b->GetTerminationDepthOutput())) << where;
}

/** One shaded scene, seen obliquely from the anterior side, rendered without (first) and with
 * (second) empty-space skipping. */
std::array<Filter::Pointer, 2>
RenderWithoutAndWithSkipping(const VolumeType * ref, const VolumeType * dep, TransferFunction * rtf,
                             TransferFunction * dtf, unsigned width, unsigned height, double step, double azimuth,
                             double elevation, Mode mode, DepthLimit limit)
{
  std::array<Filter::Pointer, 2> out;
  for (int i = 0; i < 2; ++i)
  {
    out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, width, height, step);
    out[i]->GetCamera()->SetAzimuth(azimuth);
    out[i]->GetCamera()->SetElevation(elevation);
    out[i]->SetShading(true);
    out[i]->SetMode(mode);
    out[i]->SetDepthLimit(limit);
    out[i]->SetEmptySpaceSkipping(i == 1);
    out[i]->Update();
  }
  return out;
}
} // namespace

// Empty-space skipping leaps only over samples of opacity exactly 0: same bits, fewer samples.
TEST(DependentRenderingImageFilter, EmptySpaceSkippingChangesNoBitAndTakesFewerSamples)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  // Sparse volumes: random values in a few boxes, zero elsewhere.
  auto sparse = [&](double cx, double cy, double cz) {
    return [&, cx, cy, cz](const VolumeType::PointType & p) {
      const bool in = std::abs(p[0] - cx) < 6 && std::abs(p[1] - cy) < 5 && std::abs(p[2] - cz) < 7;
      return in ? u(rng) : 0.0f;
    };
  };
  auto ref = MakeVolume({ 40, 37, 35 }, { 1.0, 1.1, 0.9 }, sparse(-5, 3, 2));
  auto dep = MakeVolume({ 30, 28, 33 }, { 1.3, 1.4, 1.0 }, sparse(6, -4, -3));
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.3);
  for (DepthLimit limit : { DepthLimit::SinglePass, DepthLimit::TwoPass })
    for (Mode mode : { Mode::Fused, Mode::Dependent, Mode::Independent })
    {
      const auto out = RenderWithoutAndWithSkipping(ref, dep, rtf, dtf, 45, 41, 0.37, 31, -12, mode, limit);
      ExpectSameOutputs(out[0], out[1], ::testing::Message() << mode << limit);
      EXPECT_LT(out[1]->GetReferenceSampleCount(), out[0]->GetReferenceSampleCount() / 2);
      EXPECT_LT(out[1]->GetDependentSampleCount(), out[0]->GetDependentSampleCount());
      EXPECT_GT(out[1]->GetReferenceEmptyFraction(), 0.5);
    }
}

namespace
{
/** Random values in [0, 1) in a box of half-extents `big` around c and one of half-extents
 * `small` around (-c[0], -c[1], 0); 0 elsewhere. */
std::function<float(const VolumeType::PointType &)>
SparseBoxes(std::mt19937 & rng, std::array<double, 3> c, std::array<double, 3> big, std::array<double, 3> small)
{
  return [&rng, c, big, small](const VolumeType::PointType & p) {
    const bool in =
      (std::abs(p[0] - c[0]) < big[0] && std::abs(p[1] - c[1]) < big[1] && std::abs(p[2] - c[2]) < big[2]) ||
      (std::abs(p[0] + c[0]) < small[0] && std::abs(p[1] + c[1]) < small[1] && std::abs(p[2]) < small[2]);
    return in ? std::uniform_real_distribution<float>(0.0f, 1.0f)(rng) : 0.0f;
  };
}

/** f(limit, vectorized) for both traversals, with the batches (and the footprint's cells four at a
 * time) and without. */
void
ForEachTraversal(const std::function<void(DepthLimit, bool)> & f)
{
  for (DepthLimit limit : { DepthLimit::SinglePass, DepthLimit::TwoPass })
  {
    for (bool vectorized : { true, false })
    {
      f(limit, vectorized);
    }
  }
}

/** A reference and a dependent of sparse boxes on one anisotropic voxel grid (44x39x41), which
 * overlap in part. */
void
BoxesOnOneGrid(unsigned int seed, VolumeType::Pointer & ref, VolumeType::Pointer & dep)
{
  std::mt19937 rng(seed);
  auto boxes = [&](double cx, double cy, double cz) {
    return SparseBoxes(rng, { cx, cy, cz }, { 7, 6, 8 }, { 3, 4, 3 });
  };
  ref = MakeVolume({ 44, 39, 41 }, { 1.0, 1.2, 0.8 }, boxes(-4, 3, 2));
  dep = MakeVolume({ 44, 39, 41 }, { 1.0, 1.2, 0.8 }, boxes(5, -2, -3));
}
} // namespace

// A PET resampled onto the MRI: both volumes on one voxel grid, so the single pass leaps over
// the blocks empty in both and samples each volume only in its own visible blocks. Sparse boxes
// that overlap in part, seen obliquely, so rays cross blocks empty in one volume only.
TEST(DependentRenderingImageFilter, SkippingOnOneVoxelGridChangesNoBitAndTakesFewerSamples)
{
  VolumeType::Pointer ref, dep;
  BoxesOnOneGrid(23, ref, dep);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.3);
  for (double azimuth : { 0.0, 37.0, 101.0 })
    for (bool shading : { false, true })
    {
      Filter::Pointer out[3];
      for (int i = 0; i < 3; ++i)
      {
        out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 47, 43, 0.31);
        out[i]->GetCamera()->SetAzimuth(azimuth);
        out[i]->GetCamera()->SetElevation(17);
        out[i]->SetShading(shading);
        out[i]->SetMode(Mode::Fused);
        // 0: no skipping, 1: single pass with skipping, 2: two passes with skipping.
        out[i]->SetEmptySpaceSkipping(i > 0);
        out[i]->SetDepthLimit(i == 2 ? DepthLimit::TwoPass : DepthLimit::SinglePass);
        out[i]->Update();
      }
      for (int i = 1; i < 3; ++i)
      {
        ExpectSameOutputs(out[0], out[i], ::testing::Message() << azimuth << " " << i);
      }
      EXPECT_LT(out[1]->GetReferenceSampleCount(), out[0]->GetReferenceSampleCount() / 2);
      EXPECT_LT(out[1]->GetDependentSampleCount(), out[0]->GetDependentSampleCount() / 2);
    }
}

// A turntable: one filter kept across frames, as `bench` and an interactive viewer use it. From
// its second frame on, the footprint's depths come from the surface cells and only the blocks
// with an empty neighbour ahead give its exits (per view); every frame must still have the bits
// of a filter that skips nothing, in both traversals.
TEST(DependentRenderingImageFilter, TurntableFramesAfterTheFirstChangeNoBit)
{
  VolumeType::Pointer ref, dep;
  BoxesOnOneGrid(31, ref, dep);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.3);
  ForEachTraversal([&](DepthLimit limit, bool vectorized) {
    auto kept = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 47, 43, 0.31);
    kept->SetMode(Mode::Fused);
    kept->SetShading(true);
    kept->SetDepthLimit(limit);
    kept->SetVectorized(vectorized); // the batches, and the footprint's cells four at a time
    for (double azimuth : { 0.0, 53.0, 131.0, 199.0, 277.0, 340.0 })
    {
      kept->GetCamera()->SetAzimuth(azimuth);
      kept->GetCamera()->SetElevation(azimuth > 150.0 ? -23.0 : 17.0);
      kept->Update();
      if (azimuth > 0.0)
      {
        ASSERT_GT(kept->GetFootprintSurfaceCells(), 100u) << "the later frames no longer use the cells";
      }
      auto plain = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 47, 43, 0.31);
      plain->GetCamera()->SetAzimuth(azimuth);
      plain->GetCamera()->SetElevation(azimuth > 150.0 ? -23.0 : 17.0);
      plain->SetMode(Mode::Fused);
      plain->SetShading(true);
      plain->SetEmptySpaceSkipping(false);
      plain->Update();
      EXPECT_TRUE(SameBits(kept->GetReferenceOutput(), plain->GetReferenceOutput()))
        << azimuth << " " << limit << " " << vectorized;
      EXPECT_TRUE(SameBits(kept->GetDependentOutput(), plain->GetDependentOutput()))
        << azimuth << " " << limit << " " << vectorized;
      EXPECT_TRUE(SameBits(kept->GetTerminationDepthOutput(), plain->GetTerminationDepthOutput()))
        << azimuth;
      EXPECT_LT(kept->GetReferenceSampleCount(), plain->GetReferenceSampleCount() / 2) << azimuth;
    }
  });
}

// A dependent whose colour is infinite where it is transparent: its samples of opacity 0 must
// still leave the picture alone (0 x inf is NaN, so they are not composited: the table's
// HasFiniteColors), batched or not, and the picture is the one with a finite colour there.
TEST(DependentRenderingImageFilter, InfiniteColoursWhereTransparentChangeNothing)
{
  // The dependent's function over [0, 1] (the table's range from 0), transparent up to 0.5.
  auto ramp = Ramp(0.5, 0.0, 1.0, 0.3);
  VolumeType::Pointer ref, dep;
  BoxesOnOneGrid(7, ref, dep);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6);
  ForEachTraversal([&](DepthLimit limit, bool vectorized) {
    Filter::Pointer out[2];
    for (int i = 0; i < 2; ++i)
    {
      // Up to 0.3: two table entries or more below where the opacity starts, so no sample
      // with an opacity blends an infinite colour.
      const double color = i == 0 ? std::numeric_limits<double>::infinity() : 0.25;
      auto dtf = WrappedTransferFunction::New();
      dtf->Set(
        ramp,
        [color](double value, const PhongParameters & phong, const TransferFunction & function) {
          Classification c = function.Evaluate(value, phong);
          if (value < 0.3)
          {
            c.Color = { { color, color, color } };
          }
          return c;
        },
        0.0);
      out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 37, 33, 0.43);
      out[i]->GetCamera()->SetAzimuth(31.0);
      out[i]->GetCamera()->SetElevation(-12.0);
      out[i]->SetMode(Mode::Fused);
      out[i]->SetShading(true);
      out[i]->SetDepthLimit(limit);
      out[i]->SetVectorized(vectorized);
      out[i]->Update();
    }
    EXPECT_TRUE(SameBits(out[0]->GetDependentOutput(), out[1]->GetDependentOutput())) << limit << vectorized;
    EXPECT_TRUE(SameBits(out[0]->GetReferenceOutput(), out[1]->GetReferenceOutput())) << limit << vectorized;
    double alpha = 0.0;
    for (unsigned j = 0; j < 33; ++j)
      for (unsigned i = 0; i < 37; ++i)
      {
        const auto p = Pixel(out[0]->GetDependentOutput(), i, j);
        ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[3])) << i << "," << j;
        alpha += p[3];
      }
    EXPECT_GT(alpha, 10.0) << "the dependent shows"; // the comparison is about something
    EXPECT_GT(out[0]->GetDependentSampleCount(), 1000u);
  });
}

// The four-lane batches (AVX2) against the scalar loops, in the single pass over a pair on one
// voxel grid (fused and dependent modes), the two-pass traversal's reference pass and reference
// mode: sparse random boxes with NaN and infinite voxels, anisotropic spacing, a flipped axis, steps that put
// the ray's last lanes past its end, oblique views, shading on and off, a clip box, and a cut box
// that splits rays in two. Every bit the same, with rays and dependents turning opaque; and the
// batches did run where the CPU has AVX2.
TEST(DependentRenderingImageFilter, FourSamplesAtATimeChangeNoBit)
{
  std::mt19937 rng(31);
  auto boxes = [&](double cx, double cy, double cz) {
    return SparseBoxes(rng, { cx, cy, cz }, { 9, 7, 8 }, { 4, 5, 4 });
  };
  auto ref = MakeVolume({ 47, 38, 43 }, { 0.9, 1.3, 0.7 }, boxes(-4, 3, 2));
  auto dep = MakeVolume({ 47, 38, 43 }, { 0.9, 1.3, 0.7 }, boxes(5, -2, -3));
  // Voxels that are not finite, in both volumes: their cells stay visible, and the lanes that
  // read them are empty in the four-wide table lookups as in the scalar ones.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ref->SetPixel({ { 20, 20, 21 } }, nan);
  ref->SetPixel({ { 21, 21, 22 } }, -inf);
  ref->SetPixel({ { 19, 19, 20 } }, inf);
  dep->SetPixel({ { 28, 17, 17 } }, nan);
  dep->SetPixel({ { 29, 16, 15 } }, inf);
  dep->SetPixel({ { 27, 18, 18 } }, -inf);
  auto flipped = ref->GetDirection();
  flipped[1][1] = -1.0;
  auto refFlipped = MakeVolume({ 47, 38, 43 }, { 0.9, 1.3, 0.7 }, boxes(-4, 3, 2));
  auto depFlipped = MakeVolume({ 47, 38, 43 }, { 0.9, 1.3, 0.7 }, boxes(5, -2, -3));
  refFlipped->SetDirection(flipped);
  depFlipped->SetDirection(flipped);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6, 0.2, 1.0);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.9, 0.0, 1.0);
  int batched = 0;
  long terminated = 0, dependentOpaque = 0;
  const Mode modes[4] = { Mode::Fused, Mode::Fused, Mode::Reference, Mode::Dependent };
  for (int traversal = 0; traversal < 4; ++traversal)
    for (int pair = 0; pair < 2; ++pair)
      for (double step : { 0.23, 0.5, 1.7 })
        for (double azimuth : { 0.0, 41.0, 133.0 })
          for (bool shading : { false, true })
          {
            Filter::Pointer out[2];
            for (int i = 0; i < 2; ++i)
            {
              out[i] = MakeFilter(pair ? refFlipped.GetPointer() : ref.GetPointer(),
                                  pair ? depFlipped.GetPointer() : dep.GetPointer(), rtf, dtf,
                                  CameraEnums::View::Anterior, 37, 33, step);
              out[i]->GetCamera()->SetAzimuth(azimuth);
              out[i]->GetCamera()->SetElevation(-23);
              out[i]->SetShading(shading);
              out[i]->SetMode(modes[traversal]);
              out[i]->SetDepthLimit(traversal == 1 ? DepthLimit::TwoPass : DepthLimit::SinglePass);
              out[i]->SetVectorized(i == 1);
              if (azimuth == 41.0)
              {
                out[i]->SetClipBox({ { -12.0, 9.0, -30.0, 30.0, -5.0, 11.0 } });
              }
              if (azimuth == 133.0)
              {
                out[i]->SetCutBox({ { -3.0, 4.0, -4.0, 2.0, -30.0, 30.0 } }); // two runs per ray
              }
              out[i]->Update();
            }
            ASSERT_FALSE(out[0]->GetUsedVectorized());
            batched += out[1]->GetUsedVectorized() ? 1 : 0;
            ExpectSameOutputs(out[0], out[1], ::testing::Message() << traversal << " " << step << " " << azimuth);
            EXPECT_EQ(out[0]->GetReferenceSampleCount(), out[1]->GetReferenceSampleCount());
            EXPECT_EQ(out[0]->GetDependentSampleCount(), out[1]->GetDependentSampleCount());
            const FloatImageType * depth = out[1]->GetTerminationDepthOutput();
            const RGBAImageType * d = out[1]->GetDependentOutput();
            for (std::size_t p = 0; p < depth->GetBufferedRegion().GetNumberOfPixels(); ++p)
            {
              terminated += std::isfinite(depth->GetBufferPointer()[p]) ? 1 : 0;
              dependentOpaque += d->GetBufferPointer()[p][3] >= 0.97f ? 1 : 0;
            }
          }
  EXPECT_EQ(batched, HasAVX2() ? 144 : 0);
  EXPECT_GT(terminated, 1000);     // rays that end in the batched loops
  EXPECT_GT(dependentOpaque, 100); // and dependents that turn opaque there
}

// The dependent on its own grid (coarser, turned, shifted, through a rigid transform): both
// volumes located four lanes wide in their own index spaces composite the samples of the scalar
// loop, but the dependent's only where its grid in the reference's layout says it may be visible
// (on a classification's first frame its blocks, and its own cells; from the second frame its cells
// in that layout instead of its own, so its sample count differs, fewer on a smooth PET, a few more
// on these random boxes), so the same bits and reference samples, in fused and dependent mode,
// with and without shading, cutting, non-finite voxels and a dependent whose grid skips nothing.
TEST(DependentRenderingImageFilter, FourSamplesAtATimeOnTheDependentsOwnGridChangeNoBit)
{
  std::mt19937 rng(47);
  auto ref = MakeVolume({ 45, 39, 41 }, { 0.9, 1.1, 0.8 },
                        SparseBoxes(rng, { -3, 2, 1 }, { 9, 7, 8 }, { 4, 5, 4 }));
  VolumeType::DirectionType turned;
  turned.SetIdentity();
  const double c = std::cos(0.4), s = std::sin(0.4);
  turned[0][0] = c, turned[0][1] = -s, turned[1][0] = s, turned[1][1] = c;
  VolumeType::PointType origin;
  origin[0] = -21.0, origin[1] = -17.0, origin[2] = -14.0;
  auto dep = MakeVolume({ 19, 17, 15 }, { 2.1, 2.3, 1.9 },
                        SparseBoxes(rng, { 4, -2, -3 }, { 9, 8, 8 }, { 5, 5, 5 }), &turned, &origin);
  dep->SetPixel({ { 9, 8, 7 } }, std::numeric_limits<float>::quiet_NaN());
  dep->SetPixel({ { 10, 7, 8 } }, std::numeric_limits<float>::infinity());
  auto transform = itk::Euler3DTransform<double>::New();
  transform->SetRotation(0.05, -0.08, 0.11);
  itk::Euler3DTransform<double>::OutputVectorType t;
  t[0] = 1.5, t[1] = -2.0, t[2] = 0.7;
  transform->SetTranslation(t);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6, 0.2, 1.0);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.9, 0.0, 1.0);
  auto fog = Ramp(-1.0, 0.002, 1.0, 0.9, 0.0, 1.0); // visible everywhere: no empty dependent block
  int batched = 0;
  long terminated = 0;
  for (int variant = 0; variant < 3; ++variant)
    for (double step : { 0.23, 0.6, 1.7 })
      for (double azimuth : { 0.0, 41.0, 133.0 })
        for (bool shading : { false, true })
        {
          // Scalar; batched on a classification's first frame (the dependent's grid in the
          // reference's layout has its blocks only); batched on its second frame (its cells too).
          Filter::Pointer out[3];
          for (int i = 0; i < 3; ++i)
          {
            out[i] = MakeFilter(ref, dep, rtf, variant == 2 ? fog.GetPointer() : dtf.GetPointer(),
                                CameraEnums::View::Anterior, 37, 33, step);
            out[i]->SetTransform(transform);
            out[i]->GetCamera()->SetAzimuth(azimuth);
            out[i]->GetCamera()->SetElevation(-23);
            out[i]->SetShading(shading);
            out[i]->SetMode(variant == 1 ? Mode::Dependent : Mode::Fused);
            out[i]->SetVectorized(i >= 1);
            if (azimuth == 41.0)
            {
              out[i]->SetClipBox({ { -12.0, 9.0, -30.0, 30.0, -5.0, 11.0 } });
            }
            if (azimuth == 133.0)
            {
              out[i]->SetCutBox({ { -3.0, 4.0, -4.0, 2.0, -30.0, 30.0 } });
            }
            out[i]->Update();
            if (i == 2)
            {
              out[i]->Modified();
              out[i]->Update();
            }
          }
          ASSERT_FALSE(out[0]->GetUsedVectorized());
          ASSERT_TRUE(out[1]->GetUsedSinglePass());
          for (int i = 1; i < 3; ++i)
          {
            batched += out[i]->GetUsedVectorized() ? 1 : 0;
            ExpectSameOutputs(out[0], out[i], ::testing::Message() << i << " " << variant << " " << step << " " << azimuth);
            EXPECT_EQ(out[0]->GetReferenceSampleCount(), out[i]->GetReferenceSampleCount());
          }
          // The first frame tests the dependent's own cells as the scalar loop does: the same samples.
          EXPECT_LE(out[1]->GetDependentSampleCount(), out[0]->GetDependentSampleCount());

          const FloatImageType * depth = out[1]->GetTerminationDepthOutput();
          for (std::size_t p = 0; p < depth->GetBufferedRegion().GetNumberOfPixels(); ++p)
          {
            terminated += std::isfinite(depth->GetBufferPointer()[p]) ? 1 : 0;
          }
        }
  EXPECT_EQ(batched, HasAVX2() ? 108 : 0);
  EXPECT_GT(terminated, 500);
}

// A pair on one voxel grid whose dependent is visible everywhere has no pair grid (no block empty
// in both): the single pass then takes the four-sample loop of two grids, with the dependent's
// grid mapped onto the reference's layout by the identity; the same bits as the scalar loop.
TEST(DependentRenderingImageFilter, FourSamplesAtATimeOnOneGridWithoutAPairGridChangeNoBit)
{
  std::mt19937 rng(53);
  auto ref = MakeVolume({ 41, 36, 39 }, { 0.9, 1.3, 0.7 }, SparseBoxes(rng, { -4, 3, 2 }, { 9, 7, 8 }, { 4, 5, 4 }));
  auto dep = MakeVolume({ 41, 36, 39 }, { 0.9, 1.3, 0.7 }, SparseBoxes(rng, { 5, -2, -3 }, { 9, 7, 8 }, { 4, 5, 4 }));
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6, 0.2, 1.0);
  auto fog = Ramp(-1.0, 0.002, 1.0, 0.9, 0.0, 1.0); // visible everywhere
  int batched = 0;
  for (double azimuth : { 0.0, 67.0 })
    for (bool shading : { false, true })
    {
      Filter::Pointer out[2];
      for (int i = 0; i < 2; ++i)
      {
        out[i] = MakeFilter(ref, dep, rtf, fog, CameraEnums::View::Anterior, 35, 31, 0.4);
        out[i]->GetCamera()->SetAzimuth(azimuth);
        out[i]->GetCamera()->SetElevation(-23);
        out[i]->SetShading(shading);
        out[i]->SetVectorized(i == 1);
        out[i]->Update();
      }
      batched += out[1]->GetUsedVectorized() ? 1 : 0;
      ExpectSameOutputs(out[0], out[1], ::testing::Message() << azimuth);
      EXPECT_EQ(out[0]->GetReferenceSampleCount(), out[1]->GetReferenceSampleCount());
      EXPECT_GT(out[1]->GetDependentSampleCount(), 0u);
    }
  EXPECT_EQ(batched, HasAVX2() ? 4 : 0);
}

// Values of 1e31 and beyond, where the tables compute positions in double (HasFloatPositions is
// false) and the shading's gradients take the double path: the batches then take each lane's
// table entry one by one, with the same bits as the scalar loops, in the single pass and the
// reference pass.
TEST(DependentRenderingImageFilter, FourSamplesAtATimeChangeNoBitWhereTablePositionsNeedDouble)
{
  std::mt19937 rng(37);
  const float scale = 1e31f;
  auto boxes = [&](double cx, double cy, double cz) {
    auto unit = SparseBoxes(rng, { cx, cy, cz }, { 9, 7, 8 }, { 4, 5, 4 });
    return [unit, scale](const VolumeType::PointType & p) { return scale * unit(p); };
  };
  auto ref = MakeVolume({ 41, 36, 39 }, { 0.9, 1.3, 0.7 }, boxes(-4, 3, 2));
  auto dep = MakeVolume({ 41, 36, 39 }, { 0.9, 1.3, 0.7 }, boxes(5, -2, -3));
  auto rtf = Ramp(0.3 * scale, 0.0, 1.0 * scale, 0.6, 0.2, 1.0);
  auto dtf = Ramp(0.1 * scale, 0.0, 1.0 * scale, 0.9, 0.0, 1.0);
  for (const TransferFunction * f : { rtf.GetPointer(), dtf.GetPointer() })
  {
    ClassificationTable table;
    table.Build(*f, PhongParameters(), 0.5);
    ASSERT_FALSE(table.HasFloatPositions());
  }
  int batched = 0;
  long terminated = 0;
  for (Mode mode : { Mode::Fused, Mode::Reference })
    for (double azimuth : { 0.0, 41.0 })
      for (bool shading : { false, true })
      {
        Filter::Pointer out[2];
        for (int i = 0; i < 2; ++i)
        {
          out[i] = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Anterior, 33, 29, 0.5);
          out[i]->GetCamera()->SetAzimuth(azimuth);
          out[i]->GetCamera()->SetElevation(-23);
          out[i]->SetShading(shading);
          out[i]->SetMode(mode);
          out[i]->SetVectorized(i == 1);
          out[i]->Update();
        }
        batched += out[1]->GetUsedVectorized() ? 1 : 0;
        ExpectSameOutputs(out[0], out[1], ::testing::Message() << azimuth);
        EXPECT_EQ(out[0]->GetReferenceSampleCount(), out[1]->GetReferenceSampleCount());
        EXPECT_EQ(out[0]->GetDependentSampleCount(), out[1]->GetDependentSampleCount());
        const FloatImageType * depth = out[1]->GetTerminationDepthOutput();
        for (std::size_t p = 0; p < depth->GetBufferedRegion().GetNumberOfPixels(); ++p)
        {
          terminated += std::isfinite(depth->GetBufferPointer()[p]) ? 1 : 0;
        }
      }
  EXPECT_EQ(batched, HasAVX2() ? 8 : 0);
  EXPECT_GT(terminated, 100); // rays that end in the batched loops
}

// A lattice of bright voxels, one in every block: no block is empty, but most cells are, so the
// cell flags alone skip; the same bits as without skipping, single- and two-pass, for a dependent
// on the reference's grid and on its own.
TEST(DependentRenderingImageFilter, TransparentCellsInBlocksWithoutEmptyOnesAreSkippedWithTheSameBits)
{
  const std::array<unsigned, 3> n{ { 30, 27, 25 } };
  // Voxels whose indices are all multiples of 4 (every block of 4^3 cells has one), at value v.
  auto lattice = [](const std::array<unsigned, 3> & size, const std::array<double, 3> & spacing, float v) {
    return MakeVolume(size, spacing, [size, spacing, v](const VolumeType::PointType & p) {
      bool on = true;
      for (int a = 0; a < 3; ++a)
      {
        const long i = std::lround(p[a] / spacing[a] + 0.5 * (size[a] - 1)); // centred grid
        on = on && i % 4 == 0;
      }
      return on ? v : 0.0f;
    });
  };
  auto ref = lattice(n, { 1, 1, 1 }, 1.0f);
  auto depSame = lattice(n, { 1, 1, 1 }, 0.8f);
  auto depOwn = lattice({ 26, 29, 23 }, { 1.1, 0.9, 1.05 }, 0.9f);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.9);
  auto dtf = Ramp(0.2, 0.0, 1.0, 0.7);
  for (const auto & dep : { depSame, depOwn })
    for (DepthLimit limit : { DepthLimit::SinglePass, DepthLimit::TwoPass })
    {
      const auto out = RenderWithoutAndWithSkipping(ref, dep, rtf, dtf, 41, 39, 0.29, 23, -9, Mode::Fused, limit);
      EXPECT_EQ(out[1]->GetReferenceEmptyFraction(), 0.0); // no block to leap over
      EXPECT_EQ(out[1]->GetDependentEmptyFraction(), 0.0);
      ExpectSameOutputs(out[0], out[1], ::testing::Message() << limit);
      EXPECT_LT(out[1]->GetReferenceSampleCount(), out[0]->GetReferenceSampleCount() / 2);
      EXPECT_LT(out[1]->GetDependentSampleCount(), out[0]->GetDependentSampleCount() / 2);
    }
}

// The filter keeps its tables and block flags across updates: a changed transfer function, step
// or Phong setting must still give what a fresh filter gives.
TEST(DependentRenderingImageFilter, ChangedTransferFunctionStepOrPhongRenderLikeAFreshFilter)
{
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto blob = [&](const VolumeType::PointType & p) {
    return std::abs(p[0]) < 8 && std::abs(p[1] - 2) < 6 && std::abs(p[2]) < 9 ? u(rng) : 0.0f;
  };
  auto ref = MakeVolume({ 36, 33, 35 }, { 1.0, 1.0, 1.0 }, blob);
  auto dep = MakeVolume({ 36, 33, 35 }, { 1.0, 1.0, 1.0 }, blob);
  auto rtf = Ramp(0.3, 0.0, 1.0, 0.6);
  auto dtf = Ramp(0.1, 0.0, 1.0, 0.3);
  auto kept = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Left, 40, 38, 0.5);
  kept->SetMode(Mode::Fused);
  kept->SetShading(true);
  kept->Update();
  for (int change = 0; change < 4; ++change)
  {
    if (change == 0)
      rtf->SetOpacityPoints({ { 0.6, 0.0 }, { 1.0, 0.9 } });
    if (change == 1)
      dtf->SetOpacityPoints({ { 0.0, 0.0 }, { 0.5, 0.8 } });
    if (change == 2)
      kept->SetStep(0.3);
    PhongParameters phong = kept->GetPhong();
    if (change == 3)
    {
      phong.Diffuse = 0.2;
      phong.Exponent = 5.0;
      kept->SetPhong(phong);
    }
    kept->Update();
    auto fresh = MakeFilter(ref, dep, rtf, dtf, CameraEnums::View::Left, 40, 38, kept->GetStep());
    fresh->SetMode(Mode::Fused);
    fresh->SetShading(true);
    fresh->SetPhong(phong);
    fresh->Update();
    EXPECT_TRUE(SameBits(kept->GetReferenceOutput(), fresh->GetReferenceOutput())) << change;
    EXPECT_TRUE(SameBits(kept->GetDependentOutput(), fresh->GetDependentOutput())) << change;
  }
}
