#include "depvrEmptySpaceGrid.h"
#include "depvrMaterialTransferFunction.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "depvrRayKernel.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace depvr;
using namespace depvr::detail;

namespace
{
/** The derivative along axis a at voxel (x, y, z), written out independently of the kernel:
 * central inside, one-sided on the faces, 0 along an axis of one voxel. */
float
Difference(const std::vector<float> & d, const long n[3], int a, long p[3])
{
  if (n[a] < 2)
  {
    return 0.0f;
  }
  auto at = [&](long q) {
    long r[3] = { p[0], p[1], p[2] };
    r[a] = q;
    return d[static_cast<std::size_t>(r[0] + n[0] * (r[1] + n[1] * r[2]))];
  };
  const long i = p[a];
  if (i == 0)
  {
    return (at(1) - at(0)) * 1.0f;
  }
  if (i == n[a] - 1)
  {
    return (at(i) - at(i - 1)) * 1.0f;
  }
  return (at(i + 1) - at(i - 1)) * 0.5f;
}
/** A dense x-fastest view of the n[0] x n[1] x n[2] voxels d. */
VolumeView
DenseView(const std::vector<float> & d, const long n[3])
{
  VolumeView view;
  view.Data = d.data();
  for (int a = 0; a < 3; ++a)
  {
    view.Size[a] = n[a];
  }
  view.Stride[0] = 1;
  view.Stride[1] = n[0];
  view.Stride[2] = n[0] * n[1];
  view.Finish();
  return view;
}
} // namespace

// Every cell's differences (the vector path inside, the scalar one on the faces) equal, bit for
// bit, the central differences at its eight corners; on volumes with faces everywhere, thin
// axes and an axis of one voxel.
TEST(RayKernel, CellDifferencesAreTheCentralDifferencesAtTheCellsCorners)
{
  const long sizes[4][3] = { { 9, 8, 7 }, { 4, 5, 6 }, { 2, 7, 5 }, { 6, 1, 5 } };
  for (const auto & n : sizes)
  {
    std::vector<float> d(static_cast<std::size_t>(n[0] * n[1] * n[2]));
    std::mt19937 rng(static_cast<unsigned>(n[0] + 10 * n[1] + 100 * n[2]));
    std::uniform_real_distribution<float> u(-3.0f, 5.0f);
    for (float & v : d)
    {
      v = u(rng);
    }
    const VolumeView view = DenseView(d, n);
    long interior = 0;
    for (long z = 0; z <= view.Hi[2]; ++z)
      for (long y = 0; y <= view.Hi[1]; ++y)
        for (long x = 0; x <= view.Hi[0]; ++x)
        {
          const double idx[3] = { x + 0.25, y + 0.5, z + 0.75 };
          Cell c;
          LocateCell(view, idx, c);
          CellGradients g;
          ComputeCellGradients(view, c, g);
          interior += (x >= 1 && y >= 1 && z >= 1 && x + 3 <= n[0] && y + 3 <= n[1] && z + 3 <= n[2]) ? 1 : 0;
          for (int a = 0; a < 3; ++a)
          {
            const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
            for (int q1 = 0; q1 < 2; ++q1)
              for (int q2 = 0; q2 < 2; ++q2)
                for (int k = 0; k < 2; ++k)
                {
                  long p[3];
                  p[a] = c.I[a] + (n[a] > 1 ? k : 0);
                  p[b1] = c.I[b1] + (n[b1] > 1 ? q1 : 0);
                  p[b2] = c.I[b2] + (n[b2] > 1 ? q2 : 0);
                  ASSERT_EQ(g.Row[a][q1][q2][k], Difference(d, n, a, p))
                    << n[0] << "x" << n[1] << "x" << n[2] << " cell " << x << "," << y << "," << z << " axis " << a;
                }
          }
        }
    if (n[0] == 9)
    {
      EXPECT_GT(interior, 10); // the vector path ran
    }
  }
}

// The gradient at a sample is the corner differences blended trilinearly (along the axis, then
// b1 = a+1, then b2 = a+2) and mapped to world by the transpose of the world -> index matrix:
// bit for bit the scalar float arithmetic written out here, and within float rounding of the
// same blend in double.
TEST(RayKernel, SampleGradientIsTheTrilinearBlendOfTheCornerDifferencesMappedToWorld)
{
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> value(-4.0f, 4.0f);
  std::uniform_real_distribution<float> fraction(0.0f, 1.0f);
  for (int trial = 0; trial < 2000; ++trial)
  {
    CellGradients cg;
    for (int a = 0; a < 3; ++a)
      for (int q1 = 0; q1 < 2; ++q1)
        for (int q2 = 0; q2 < 2; ++q2)
          for (int k = 0; k < 2; ++k)
            cg.Row[a][q1][q2][k] = value(rng);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        cg.M[i][j] = value(rng);
    Cell c{};
    for (int a = 0; a < 3; ++a)
    {
      c.F[a] = trial == 0 ? 0.0f : (trial == 1 ? 1.0f : fraction(rng));
    }
    float g[3];
    InterpolateGradient(c, cg, g);
    float gi[3];
    double gd[3];
    for (int a = 0; a < 3; ++a)
    {
      const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      float row[2][2];
      double rowd[2][2];
      for (int q1 = 0; q1 < 2; ++q1)
        for (int q2 = 0; q2 < 2; ++q2)
        {
          const float g0 = cg.Row[a][q1][q2][0], g1 = cg.Row[a][q1][q2][1];
          row[q1][q2] = g0 + c.F[a] * (g1 - g0);
          rowd[q1][q2] = (1.0 - c.F[a]) * g0 + static_cast<double>(c.F[a]) * g1;
        }
      const float r0 = row[0][0] + c.F[b1] * (row[1][0] - row[0][0]);
      const float r1 = row[0][1] + c.F[b1] * (row[1][1] - row[0][1]);
      gi[a] = r0 + c.F[b2] * (r1 - r0);
      const double d0 = (1.0 - c.F[b1]) * rowd[0][0] + c.F[b1] * rowd[1][0];
      const double d1 = (1.0 - c.F[b1]) * rowd[0][1] + c.F[b1] * rowd[1][1];
      gd[a] = (1.0 - c.F[b2]) * d0 + c.F[b2] * d1;
    }
    for (int i = 0; i < 3; ++i)
    {
      const float expected = cg.M[0][i] * gi[0] + cg.M[1][i] * gi[1] + cg.M[2][i] * gi[2];
      ASSERT_EQ(g[i], expected) << "trial " << trial << " component " << i;
      const double world = cg.M[0][i] * gd[0] + cg.M[1][i] * gd[1] + cg.M[2][i] * gd[2];
      ASSERT_NEAR(g[i], world, 1e-5 * 64.0) << "trial " << trial << " component " << i;
    }
  }
}

// Why the dependent may composite samples of opacity 0 without a branch: with finite colours
// such a sample leaves every bit of the accumulator as it was (zeros and an opaque A included),
// and a positive opacity accumulates as Add does.
TEST(RayKernel, CompositingOpacityZeroChangesNoBit)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int trial = 0; trial < 20000; ++trial)
  {
    Accumulator acc;
    if (trial % 5 != 0)
    {
      acc.R = unit(rng), acc.G = unit(rng), acc.B = trial % 7 == 0 ? 0.0f : unit(rng);
      acc.A = trial % 11 == 0 ? 1.0f : unit(rng);
    }
    const float r = unit(rng), g = trial % 3 == 0 ? 0.0f : unit(rng), b = unit(rng);
    const __m128 rgb1 = _mm_setr_ps(r, g, b, 1.0f);
    Accumulator zero = acc;
    zero.AddRGB1(trial % 2 ? 0.0f : -0.0f, rgb1);
    ASSERT_EQ(std::memcmp(&zero, &acc, sizeof acc), 0) << trial;
    const float alpha = unit(rng);
    Accumulator wide = acc, scalar = acc;
    wide.AddRGB1(alpha, rgb1);
    scalar.Add(alpha, r, g, b);
    ASSERT_EQ(std::memcmp(&wide, &scalar, sizeof wide), 0) << trial;
  }
}

// Shading from the table (the three colours and the exponent interpolated straight from it)
// against shading the entry that EntryAt interpolates: the same bits, for a function with one
// exponent (Specular's table) and materials with two (std::pow), lit, unlit and flat gradients.
TEST(RayKernel, ShadingFromTheTableEqualsShadingTheInterpolatedEntry)
{
  auto ramp = PiecewiseLinearTransferFunction::New();
  ramp->SetOpacityPoints({ { 0.0, 0.0 }, { 1.0, 0.8 } });
  ramp->SetColorPoints({ { 0.0, { { 0.1, 0.9, 0.3 } } }, { 1.0, { { 1.0, 0.2, 0.6 } } } });
  auto materials = MaterialTransferFunction::New();
  MaterialTransferFunction::Material soft, hard;
  soft.Center = 0.3;
  soft.Width = 0.4;
  soft.SpecularExponent = 3.0;
  soft.Diffuse = { { 0.9, 0.5, 0.2 } };
  hard.Center = 0.8;
  hard.Width = 0.3;
  hard.SpecularExponent = 60.0;
  hard.Specular = { { 0.8, 0.8, 1.0 } };
  materials->AddMaterial(soft);
  materials->AddMaterial(hard);
  const TransferFunction * functions[2] = { ramp.GetPointer(), materials.GetPointer() };
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), component(-3.0f, 3.0f);
  for (int which = 0; which < 2; ++which)
  {
    ClassificationTable table;
    table.Build(*functions[which], PhongParameters(), 0.5);
    ASSERT_EQ(table.HasSpecularTable(), which == 0);
    const FlatGradient flat(0.05);
    for (int trial = 0; trial < 20000; ++trial)
    {
      const auto index = static_cast<unsigned int>(unit(rng) * (table.GetNumberOfEntries() - 1)) %
                         static_cast<unsigned int>(table.GetNumberOfEntries() - 1);
      const float fraction = trial % 7 == 0 ? 0.0f : unit(rng);
      float g[3] = { component(rng), component(rng), component(rng) };
      if (trial % 11 == 0)
      {
        g[0] = g[1] = g[2] = 0.0f; // no normal
      }
      else if (trial % 13 == 0)
      {
        g[0] = 0.01f, g[1] = g[2] = 0.0f; // flat
      }
      float dir[3] = { component(rng), component(rng), component(rng) };
      const float n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (float & d : dir)
      {
        d /= n;
      }
      ClassificationTable::Entry e;
      table.EntryAt(index, fraction, e);
      alignas(16) float want[4], got[4];
      _mm_store_ps(want, ShadeSampleRGB1(table, e, g, dir, flat));
      _mm_store_ps(got, ShadeSampleRGB1At(table, index, fraction, g, dir, flat));
      ASSERT_EQ(std::memcmp(want, got, sizeof want), 0) << "function " << which << " trial " << trial;
      ASSERT_EQ(got[3], 1.0f);
      // And both as the scalar Phong, written out channel by channel (gradients here are far
      // inside float's range, so its double branch does not apply).
      float scalar[3];
      const float len2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
      const bool lit = len2 > flat.SquaredF;
      const float ndotl = lit ? (g[0] * dir[0] + g[1] * dir[1] + g[2] * dir[2]) / std::sqrt(len2) : 0.0f;
      const float diffuse = ndotl > 0.0f ? ndotl : 0.0f;
      const float specular = diffuse > 0.0f ? table.Specular(diffuse, e.Exponent) : 0.0f;
      for (int k = 0; k < 3; ++k)
      {
        const float c = lit ? e.Ambient[k] + e.Diffuse[k] * diffuse + e.Specular[k] * specular
                            : std::min(1.0f, e.Ambient[k] + e.Diffuse[k]);
        scalar[k] = c < 1.0f ? c : 1.0f;
        ASSERT_EQ(std::memcmp(&scalar[k], &got[k], sizeof(float)), 0) << "function " << which << " trial " << trial;
      }
    }
  }
}

namespace
{
/** The batch kernels are inlined into AVX2 code only. */
__attribute__((target("avx2"))) void
LocateAndInterpolateBatch(const VolumeView & view, const double origin[3], const double delta[3], long k,
                          const unsigned long blocks[2], CellBatch & b)
{
  LocateBatch(view, origin, delta, k, blocks, b);
  TrilinearBatch(view.Data, view.Next, b, 0);
}
} // namespace

// Four samples located and interpolated at once (AVX2) are, lane by lane and bit for bit, the
// scalar LocateCellIndex and Trilinear of the same positions origin + k * delta, and the block
// index the grid's BlockOf: random rays through volumes with an axis of one voxel, rays on a face
// and up to kFaceTolerance outside it, and lanes past the domain's ends (clamped cells,
// extrapolated weights, as lanes past a ray's end get).
TEST(RayKernel, FourLaneBatchesLocateAndInterpolateAsTheScalarKernel)
{
  if (!HasAVX2())
  {
    GTEST_SKIP() << "the CPU has no AVX2: the renderer runs the scalar kernel only";
  }
  const long sizes[3][3] = { { 23, 17, 19 }, { 9, 1, 12 }, { 2, 30, 5 } };
  std::mt19937 rng(43);
  long outside = 0;
  for (const auto & n : sizes)
  {
    std::vector<float> d(static_cast<std::size_t>(n[0] * n[1] * n[2]));
    std::uniform_real_distribution<float> value(-2.0f, 7.0f);
    for (float & v : d)
    {
      v = value(rng);
    }
    const VolumeView view = DenseView(d, n);
    ASSERT_TRUE(BatchLocatable(view));
    EmptySpaceGrid grid;
    grid.Build(view);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int trial = 0; trial < 3000; ++trial)
    {
      double origin[3], delta[3];
      for (int a = 0; a < 3; ++a)
      {
        const double hi = static_cast<double>(n[a] - 1);
        // Some rays on a face, some a tolerance outside it.
        origin[a] = trial % 7 == 0 ? 0.0 : (trial % 11 == 0 ? -kFaceTolerance : unit(rng) * hi);
        delta[a] = n[a] > 1 ? (unit(rng) - 0.5) * 0.9 : 0.0;
      }
      const long k = static_cast<long>(unit(rng) * 6.0);
      CellBatch b;
      LocateAndInterpolateBatch(view, origin, delta, k, grid.GetBlocksPerAxis(), b);
      for (int l = 0; l < 4; ++l)
      {
        const double kd = static_cast<double>(k + l);
        const double idx[3] = { origin[0] + kd * delta[0], origin[1] + kd * delta[1], origin[2] + kd * delta[2] };
        for (int a = 0; a < 3; ++a)
        {
          outside += idx[a] < 0.0 || idx[a] > static_cast<double>(n[a] - 1) ? 1 : 0;
        }
        Cell c = CellOf(view);
        LocateCellIndex(view, idx, c);
        Cell lane = CellOf(view);
        b.CellAt(l, lane);
        for (int a = 0; a < 3; ++a)
        {
          ASSERT_EQ(lane.I[a], c.I[a]) << trial << " lane " << l << " axis " << a;
          ASSERT_EQ(lane.F[a], c.F[a]) << trial << " lane " << l << " axis " << a;
        }
        ASSERT_EQ(lane.Base, c.Base);
        ASSERT_EQ(static_cast<std::size_t>(b.Block[l]), grid.BlockOf(c));
        ASSERT_EQ(b.Value[0][l], Trilinear(view.Data, c)) << trial << " lane " << l;
      }
    }
  }
  EXPECT_GT(outside, 1000); // lanes past the ends were checked too
}

// TrilinearBatch loads a cell's two voxels along x as one pair, so a volume of one voxel along x
// (whose pair would reach past its row, or its buffer) goes to the scalar kernel; so does one
// whose x is not stored fastest.
TEST(RayKernel, BatchesServeOnlyVolumesWithAdjacentPairsAlongX)
{
  const long thin[3] = { 1, 6, 5 }, flat[3] = { 2, 6, 1 };
  const std::vector<float> d(30, 1.0f);
  EXPECT_FALSE(BatchLocatable(DenseView(d, thin)));
  EXPECT_TRUE(BatchLocatable(DenseView(d, flat)));
  VolumeView transposed = DenseView(d, flat);
  std::swap(transposed.Stride[0], transposed.Stride[1]);
  EXPECT_FALSE(BatchLocatable(transposed));
}
