// Micro-benchmarks of the renderer's inner loops (Google Benchmark): one sample (locate the
// cell, interpolate, classify, composite) and the cell traversal with empty-space leaps.
#include "depvrEmptySpaceGrid.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrRayKernel.h"
#include "benchmark/benchmark.h"
#include <random>
#include <vector>

using namespace depvr;
using namespace depvr::detail;

namespace
{
struct Scene
{
  std::vector<float> Voxels;
  VolumeView View;
  ClassificationTable Table;
  EmptySpaceGrid Grid;

  explicit Scene(long n, double emptyFraction)
  {
    Voxels.resize(static_cast<std::size_t>(n * n * n));
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (long z = 0; z < n; ++z)
      for (long y = 0; y < n; ++y)
        for (long x = 0; x < n; ++x)
          Voxels[static_cast<std::size_t>(x + n * (y + n * z))] = z < emptyFraction * n ? 0.0f : u(rng);
    View.Data = Voxels.data();
    for (int a = 0; a < 3; ++a)
      View.Size[a] = n;
    View.Stride[0] = 1;
    View.Stride[1] = n;
    View.Stride[2] = n * n;
    View.Finish();
    auto f = PiecewiseLinearTransferFunction::New();
    f->SetOpacityPoints({ { 0.2, 0.0 }, { 1.0, 0.05 } });
    f->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
    Table.Build(*f, PhongParameters(), 0.5);
    Grid.Build(View);
    Grid.Classify(Table, View);
  }
};

/** Sample + classify + composite along a diagonal ray, unshaded. */
void
SampleClassifyComposite(benchmark::State & state)
{
  Scene scene(128, 0.0);
  const IndexRay ray{ { 1.0, 2.0, 0.5 }, { 0.577, 0.577, 0.577 }, { 1.0 / 0.577, 1.0 / 0.577, 1.0 / 0.577 } };
  for (auto _ : state)
  {
    Accumulator acc;
    for (long k = 0; k < 200; ++k)
    {
      const double t = 0.5 * k;
      const double idx[3] = { ray.A[0] + t * ray.B[0], ray.A[1] + t * ray.B[1], ray.A[2] + t * ray.B[2] };
      Cell cell;
      LocateCell(scene.View, idx, cell);
      const float value = Trilinear(scene.View.Data, cell);
      float e[4];
      scene.Table.UnshadedAt(scene.Table.Position(value), e);
      acc.Add(e[0], e[1], e[2], e[3]);
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(SampleClassifyComposite);

/** The same with Phong shading: gradient from central differences at the cell's voxels. */
void
SampleShadeComposite(benchmark::State & state)
{
  Scene scene(128, 0.0);
  const IndexRay ray{ { 1.0, 2.0, 0.5 }, { 0.577, 0.577, 0.577 }, { 1.0 / 0.577, 1.0 / 0.577, 1.0 / 0.577 } };
  const float dir[3] = { 0.577f, 0.577f, 0.577f };
  for (auto _ : state)
  {
    Accumulator acc;
    for (long k = 0; k < 200; ++k)
    {
      const double t = 0.5 * k;
      const double idx[3] = { ray.A[0] + t * ray.B[0], ray.A[1] + t * ray.B[1], ray.A[2] + t * ray.B[2] };
      Cell cell;
      LocateCell(scene.View, idx, cell);
      const float value = Trilinear(scene.View.Data, cell);
      unsigned int i;
      float f;
      const float alpha = scene.Table.AlphaStepAt(scene.Table.Position(value), i, f);
      ClassificationTable::Entry e;
      scene.Table.EntryAt(i, f, e);
      float g[3], rgb[3];
      GradientAt(scene.View, cell, g);
      ShadeSample(scene.Table, e, g, dir, FlatGradient(), rgb);
      acc.Add(alpha, rgb[0], rgb[1], rgb[2]);
    }
    benchmark::DoNotOptimize(acc);
  }
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(SampleShadeComposite);

/** Cell traversal with leaps over empty blocks: a ray through a volume whose lower part is
 * empty (state.range(0) percent). */
void
CellTraversalWithLeaps(benchmark::State & state)
{
  Scene scene(128, state.range(0) / 100.0);
  const IndexRay ray{ { 60.3, 61.7, 0.0 }, { 0.05, 0.03, 0.998 }, { 1.0 / 0.05, 1.0 / 0.03, 1.0 / 0.998 } };
  long visited = 0;
  for (auto _ : state)
  {
    for (long k = 0; k < 250;)
    {
      const double t = 0.5 * k;
      const double idx[3] = { ray.A[0] + t * ray.B[0], ray.A[1] + t * ray.B[1], ray.A[2] + t * ray.B[2] };
      Cell cell;
      LocateCell(scene.View, idx, cell);
      if (scene.Grid.IsEmpty(cell))
      {
        k = NextSampleAfterBlock(scene.Grid, ray, cell, 0.0, 1.0 / 0.5, k);
        continue;
      }
      ++visited;
      ++k;
    }
  }
  benchmark::DoNotOptimize(visited);
  state.SetItemsProcessed(state.iterations() * 250);
}
BENCHMARK(CellTraversalWithLeaps)->Arg(0)->Arg(50)->Arg(90);

/** Locate and interpolate 200 samples of a diagonal ray one by one (the scalar kernel)... */
void
LocateAndInterpolateOneByOne(benchmark::State & state)
{
  Scene scene(128, 0.0);
  const double origin[3] = { 1.0, 2.0, 0.5 }, delta[3] = { 0.2885, 0.2885, 0.2885 };
  for (auto _ : state)
  {
    float sum = 0.0f;
    Cell cell = CellOf(scene.View);
    for (long k = 0; k < 200; ++k)
    {
      const double kd = static_cast<double>(k);
      const double idx[3] = { origin[0] + kd * delta[0], origin[1] + kd * delta[1], origin[2] + kd * delta[2] };
      LocateCellIndex(scene.View, idx, cell);
      sum += Trilinear(scene.View.Data, cell);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(LocateAndInterpolateOneByOne);

/** ... and four at a time (AVX2: LocateBatch, TrilinearBatch), as the renderer does where two or
 * more samples of a batch are taken. */
__attribute__((target("avx2"))) float
FiftyBatches(const Scene & scene, const double origin[3], const double delta[3])
{
  CellBatch b;
  float sum = 0.0f;
  for (long k = 0; k < 200; k += 4)
  {
    LocateBatch(scene.View, origin, delta, k, scene.Grid.GetBlocksPerAxis(), b);
    TrilinearBatch(scene.View.Data, scene.View.Next, b, 0);
    sum += b.Value[0][0] + b.Value[0][1] + b.Value[0][2] + b.Value[0][3];
  }
  return sum;
}

void
LocateAndInterpolateFourAtATime(benchmark::State & state)
{
  if (!HasAVX2())
  {
    state.SkipWithError("the CPU has no AVX2");
    return;
  }
  Scene scene(128, 0.0);
  const double origin[3] = { 1.0, 2.0, 0.5 }, delta[3] = { 0.2885, 0.2885, 0.2885 };
  for (auto _ : state)
  {
    benchmark::DoNotOptimize(FiftyBatches(scene, origin, delta));
  }
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(LocateAndInterpolateFourAtATime);
} // namespace

/** Classify after a transfer-function change (block flags, distances, cell flags) on a volume of
 * the size of ch2bet (181 x 217 x 181 would be; 192^3 here) with a transparent lower part:
 * what an edit in the explore view costs before the next frame. */
void
ClassifyAfterTransferFunctionChange(benchmark::State & state)
{
  Scene scene(192, static_cast<double>(state.range(0)) / 100.0);
  ClassificationTable tables[2];
  for (int i = 0; i < 2; ++i)
  {
    auto f = PiecewiseLinearTransferFunction::New();
    f->SetOpacityPoints({ { 0.3 + 0.1 * i, 0.0 }, { 1.0, 0.05 } });
    f->SetColorPoints({ { 0.0, { { 0, 0, 0 } } }, { 1.0, { { 1, 1, 1 } } } });
    tables[i].Build(*f, PhongParameters(), 0.5);
  }
  int which = 0;
  for (auto _ : state)
  {
    which = 1 - which;
    scene.Grid.Classify(tables[which], scene.View);
    benchmark::DoNotOptimize(scene.Grid.EmptyFraction());
  }
}
BENCHMARK(ClassifyAfterTransferFunctionChange)->Arg(50)->Arg(80)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
