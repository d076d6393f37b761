#include "depvrEmptySpaceFootprint.h"
#include "depvrEmptySpaceGrid.h"
#include "depvrPiecewiseLinearTransferFunction.h"
#include "gtest/gtest.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace depvr;
using namespace depvr::detail;

namespace
{
/** The view of nx x ny x nz voxels stored x fastest, identity index map. */
VolumeView
ContiguousView(const std::vector<float> & voxels, long nx, long ny, long nz)
{
  VolumeView view;
  view.Data = voxels.data();
  view.Size[0] = nx;
  view.Size[1] = ny;
  view.Size[2] = nz;
  view.Stride[0] = 1;
  view.Stride[1] = nx;
  view.Stride[2] = nx * ny;
  view.Finish();
  return view;
}

/** A volume of zeros with a few random voxels set to 1. */
struct SparseVolume
{
  std::vector<float> Voxels;
  VolumeView View;

  SparseVolume(long nx, long ny, long nz, int blobs, unsigned seed)
    : Voxels(static_cast<std::size_t>(nx * ny * nz), 0.0f)
  {
    std::mt19937 rng(seed);
    for (int b = 0; b < blobs; ++b)
    {
      const long x = std::uniform_int_distribution<long>(0, nx - 1)(rng);
      const long y = std::uniform_int_distribution<long>(0, ny - 1)(rng);
      const long z = std::uniform_int_distribution<long>(0, nz - 1)(rng);
      Voxels[static_cast<std::size_t>(x + nx * (y + ny * z))] = 1.0f;
    }
    View = ContiguousView(Voxels, nx, ny, nz);
  }
};

/** Opaque over 0.2..0.5 and 0.9..1.3 of -1..2: zero runs below, between and above. */
PiecewiseLinearTransferFunction::Pointer
TwoOpaqueRanges()
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { -1.0, 0.0 }, { 0.2, 0.0 }, { 0.35, 0.4 }, { 0.5, 0.0 }, { 0.9, 0.0 }, { 1.0, 0.6 },
                        { 1.3, 0.0 }, { 2.0, 0.0 } });
  f->SetColorPoints({ { -1.0, { { 1, 1, 1 } } }, { 2.0, { { 1, 1, 1 } } } });
  return f;
}

ClassificationTable
OpaqueAboveHalf()
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 0.0, 0.0 }, { 0.5, 0.0 }, { 0.6, 0.5 }, { 1.0, 0.5 } });
  f->SetColorPoints({ { 0.0, { { 1, 1, 1 } } }, { 1.0, { { 1, 1, 1 } } } });
  ClassificationTable table;
  table.Build(*f, PhongParameters(), 0.5);
  return table;
}

Cell
CellOfBlock(long bx, long by, long bz)
{
  Cell c{};
  c.I[0] = bx * EmptySpaceGrid::kBlock;
  c.I[1] = by * EmptySpaceGrid::kBlock;
  c.I[2] = bz * EmptySpaceGrid::kBlock;
  return c;
}
} // namespace

TEST(EmptySpaceGrid, DistanceIsTheChessboardDistanceToTheNearestVisibleBlock)
{
  SparseVolume volume(61, 47, 53, 7, 3);
  EmptySpaceGrid grid;
  grid.Build(volume.View);
  grid.Classify(OpaqueAboveHalf(), volume.View);
  const long k = EmptySpaceGrid::kBlock;
  long blocks[3];
  for (int a = 0; a < 3; ++a)
  {
    blocks[a] = (volume.View.Size[a] - 1 + k - 1) / k;
  }
  // Brute force: a block is visible when any voxel that its cells read is 1.
  std::vector<std::array<long, 3>> visible;
  for (long bz = 0; bz < blocks[2]; ++bz)
    for (long by = 0; by < blocks[1]; ++by)
      for (long bx = 0; bx < blocks[0]; ++bx)
      {
        bool any = false;
        const long b[3] = { bx, by, bz };
        long lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = b[a] * k;
          hi[a] = std::min((b[a] + 1) * k, volume.View.Size[a] - 1);
        }
        for (long z = lo[2]; z <= hi[2]; ++z)
          for (long y = lo[1]; y <= hi[1]; ++y)
            for (long x = lo[0]; x <= hi[0]; ++x)
            {
              any = any || volume.Voxels[static_cast<std::size_t>(x + 61 * (y + 47 * z))] > 0.5f;
            }
        if (any)
        {
          visible.push_back({ bx, by, bz });
        }
      }
  ASSERT_FALSE(visible.empty());
  long farthest = 0;
  for (long bz = 0; bz < blocks[2]; ++bz)
    for (long by = 0; by < blocks[1]; ++by)
      for (long bx = 0; bx < blocks[0]; ++bx)
      {
        long expected = 1L << 30;
        for (const auto & v : visible)
        {
          expected = std::min(expected, std::max({ std::abs(v[0] - bx), std::abs(v[1] - by), std::abs(v[2] - bz) }));
        }
        expected = std::min<long>(expected, EmptySpaceGrid::kMaxDistance);
        farthest = std::max(farthest, expected);
        ASSERT_EQ(static_cast<long>(grid.Distance(CellOfBlock(bx, by, bz))), expected) << bx << "," << by << "," << bz;
      }
  EXPECT_GT(farthest, 2); // the volume has empty cubes wider than one block
}

TEST(EmptySpaceGrid, LeapsSkipOnlySamplesInEmptyBlocks)
{
  SparseVolume volume(70, 66, 58, 5, 8);
  EmptySpaceGrid grid;
  grid.Build(volume.View);
  grid.Classify(OpaqueAboveHalf(), volume.View);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long leaps = 0, longLeaps = 0;
  for (int ray = 0; ray < 400; ++ray)
  {
    IndexRay r;
    double len = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      r.B[a] = n(rng);
      // A few rays along axes and diagonals, where faces are met exactly.
      if (ray % 4 == 0)
      {
        r.B[a] = a == ray % 3 ? 1.0 : 0.0;
      }
      len += r.B[a] * r.B[a];
    }
    for (int a = 0; a < 3; ++a)
    {
      r.B[a] /= std::sqrt(len);
      r.InvB[a] = r.B[a] != 0.0 ? 1.0 / r.B[a] : 0.0;
    }
    // Start inside the domain, integral or not.
    for (int a = 0; a < 3; ++a)
    {
      const double x = u(rng) * static_cast<double>(volume.View.Size[a] - 1);
      r.A[a] = ray % 8 == 0 ? std::floor(x) : x;
    }
    double t0, t1;
    ASSERT_TRUE(ClipToDomain(volume.View, r, t0, t1));
    const SampleRange s = MakeSampleRange(t0, t1, 0.25 + 0.5 * u(rng));
    for (long k = 0; k <= s.Last;)
    {
      auto locate = [&](long i, Cell & c) {
        const double t = s.T0 + static_cast<double>(i) * s.Step;
        const double idx[3] = { r.A[0] + t * r.B[0], r.A[1] + t * r.B[1], r.A[2] + t * r.B[2] };
        LocateCell(volume.View, idx, c);
      };
      Cell c;
      locate(k, c);
      if (!grid.IsEmpty(c))
      {
        ++k;
        continue;
      }
      const long next = NextSampleAfterBlock(grid, r, c, s.T0, s.InvStep, k);
      ASSERT_GT(next, k);
      for (long i = k + 1; i < std::min(next, s.Last + 1); ++i)
      {
        Cell skipped;
        locate(i, skipped);
        ASSERT_TRUE(grid.IsEmpty(skipped)) << "ray " << ray << " leapt over visible sample " << i;
      }
      ++leaps;
      longLeaps += next - k > 2 * EmptySpaceGrid::kBlock / s.Step ? 1 : 0;
      k = next;
    }
  }
  EXPECT_GT(leaps, 400);
  EXPECT_GT(longLeaps, 100); // leaps across several blocks at once happened
}

// A cell flagged transparent must have opacity exactly 0 at every point the renderer could sample
// in it, interior or end sample; and the flags must catch the cells well inside each of the
// table's zero runs (below, between and above its opaque ranges), not only mark everything
// visible. Volumes with NaN and infinite voxels and with an axis of one voxel.
TEST(EmptySpaceGrid, CellsFlaggedTransparentHaveOnlyTransparentSamples)
{
  auto f = TwoOpaqueRanges();
  ClassificationTable table;
  table.Build(*f, PhongParameters(), 0.5);
  // Value intervals that are transparent with room to spare (the runs shrunk by 0.02).
  const double runs[3][2] = { { -1.0, 0.18 }, { 0.52, 0.88 }, { 1.32, 2.0 } };

  const long sizes[2][3] = { { 23, 19, 17 }, { 9, 1, 13 } };
  for (const auto & size : sizes)
  {
    const long nx = size[0], ny = size[1], nz = size[2];
    std::vector<float> voxels(static_cast<std::size_t>(nx * ny * nz));
    std::mt19937 rng(static_cast<unsigned>(nx * 7 + ny));
    // A smooth field over [-1, 2] (so cells span few values and many lie inside one run), with
    // a few non-finite voxels.
    std::uniform_real_distribution<double> phase(0.0, 6.28);
    const double p0 = phase(rng), p1 = phase(rng), p2 = phase(rng);
    for (long z = 0; z < nz; ++z)
      for (long y = 0; y < ny; ++y)
        for (long x = 0; x < nx; ++x)
        {
          const double v = 0.5 + 1.5 * std::sin(0.31 * x + p0) * std::cos(0.23 * y + p1) * std::sin(0.19 * z + p2);
          voxels[static_cast<std::size_t>(x + nx * (y + ny * z))] = static_cast<float>(v);
        }
    voxels[5] = std::numeric_limits<float>::quiet_NaN();
    voxels[voxels.size() / 2] = std::numeric_limits<float>::infinity();
    voxels[voxels.size() - 3] = -std::numeric_limits<float>::infinity();
    const VolumeView view = ContiguousView(voxels, nx, ny, nz);
    EmptySpaceGrid grid;
    grid.Build(view);
    grid.Classify(table, view);

    std::uniform_real_distribution<double> u(0.0, 1.0);
    long caught[3] = { 0, 0, 0 };
    long transparentCells = 0, cells = 0;
    for (long z = 0; z <= view.Hi[2]; ++z)
      for (long y = 0; y <= view.Hi[1]; ++y)
        for (long x = 0; x <= view.Hi[0]; ++x)
        {
          ++cells;
          const double corner[3] = { static_cast<double>(x), static_cast<double>(y), static_cast<double>(z) };
          Cell c;
          LocateCell(view, corner, c);
          // The corners' range, in double, independently of the grid.
          double lo = HUGE_VAL, hi = -HUGE_VAL;
          bool finite = true;
          for (int q = 0; q < 8; ++q)
          {
            const float v = voxels[static_cast<std::size_t>(c.Base + ((q & 1) ? c.D[0] : 0) +
                                                            ((q & 2) ? c.D[1] : 0) + ((q & 4) ? c.D[2] : 0))];
            finite = finite && std::isfinite(v);
            lo = std::min(lo, static_cast<double>(v));
            hi = std::max(hi, static_cast<double>(v));
          }
          const bool visible = grid.IsCellVisible(c);
          for (int r = 0; r < 3; ++r)
          {
            if (finite && lo >= runs[r][0] && hi <= runs[r][1])
            {
              ASSERT_FALSE(visible) << "cell " << x << "," << y << "," << z << " lies inside zero run " << r;
              ++caught[r];
            }
          }
          if (visible)
          {
            continue;
          }
          ++transparentCells;
          for (int i = 0; i < 40; ++i)
          {
            // Corners, face points and random points of the cell.
            double idx[3];
            for (int a = 0; a < 3; ++a)
            {
              const double w = i < 8 ? ((i >> a) & 1) : (i < 14 ? (i % 2 ? 1.0 : 0.0) : u(rng));
              idx[a] = corner[a] + (view.Size[a] > 1 ? w : 0.0);
            }
            Cell s;
            LocateCell(view, idx, s);
            const float value = Trilinear(view.Data, s);
            unsigned int index;
            float fraction;
            ASSERT_EQ(SampleAlpha(table, value, true, 0.5, index, fraction), 0.0f) << x << "," << y << "," << z;
            ASSERT_EQ(SampleAlpha(table, value, false, 0.3, index, fraction), 0.0f) << x << "," << y << "," << z;
          }
        }
    for (int r = 0; r < 3; ++r)
    {
      EXPECT_GT(caught[r], 0) << "no cell inside zero run " << r << " of the " << nx << "x" << ny << "x" << nz << " volume";
    }
    EXPECT_LT(transparentCells, cells); // and some cells are visible
  }
}

// On a face of the domain a sample may lie up to kFaceTolerance outside it, so trilinear
// interpolation extrapolates by up to 1e-9 of the cell's spread. Here the spread is 1000 and the
// cell's largest value sits 1e-30 below the end of the zero run: the face sample reads the first
// opaque entry, so neither the cell nor its block may be marked transparent (margins relative to
// each end alone, 1e-35 here, missed it).
TEST(EmptySpaceGrid, CellsWhoseFaceSamplesReachPastAZeroRunStayVisible)
{
  auto f = PiecewiseLinearTransferFunction::New();
  f->SetOpacityPoints({ { 0.0, 0.0 }, { 1.0, 1.0 } }); // a zero run of one entry, at value 0
  f->SetColorPoints({ { 0.0, { { 1, 1, 1 } } }, { 1.0, { { 1, 1, 1 } } } });
  ClassificationTable table;
  table.Build(*f, PhongParameters(), 0.5);
  std::vector<float> voxels(2 * 2 * 2);
  for (std::size_t i = 0; i < voxels.size(); ++i)
  {
    voxels[i] = (i % 2 == 0) ? -1e-30f : -1000.0f; // x = 0: just below 0; x = 1: far below
  }
  const VolumeView view = ContiguousView(voxels, 2, 2, 2);
  const double face[3] = { -kFaceTolerance, 0.5, 0.5 };
  Cell c;
  LocateCell(view, face, c);
  unsigned int index;
  float fraction;
  ASSERT_GT(SampleAlpha(table, Trilinear(view.Data, c), true, 0.5, index, fraction), 0.0f)
    << "the construction no longer reaches the opaque entry";
  EmptySpaceGrid grid;
  grid.Build(view);
  grid.Classify(table, view);
  EXPECT_FALSE(grid.IsEmpty(c));
  EXPECT_TRUE(grid.IsCellVisible(c));
}

// The footprint must never be later than the first sample, along any pixel's ray, whose cell is
// in a visible block; here with an oblique, anisotropic index map and an oblique camera.
TEST(EmptySpaceFootprint, NoPixelsRayMeetsAVisibleBlockBeforeItsDepthOrAfterItsExit)
{
  SparseVolume volume(37, 29, 33, 6, 17);
  // idx = M p + O: a rotation about z by 30 degrees with spacings 1.5, 0.8 and 1.1 mm.
  const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  const double spacing[3] = { 1.5, 0.8, 1.1 };
  const double rot[3][3] = { { c30, s30, 0 }, { -s30, c30, 0 }, { 0, 0, 1 } };
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      volume.View.M[i][j] = rot[i][j] / spacing[i];
    }
    volume.View.O[i] = 0.5 * static_cast<double>(volume.View.Size[i] - 1);
  }
  EmptySpaceGrid grid;
  grid.Build(volume.View);
  grid.Classify(OpaqueAboveHalf(), volume.View);
  // An orthonormal frame looking along (1, 2, -1) / |.|.
  CameraFrame frame;
  const double n = std::sqrt(6.0);
  frame.Direction = { { 1 / n, 2 / n, -1 / n } };
  frame.Right = { { 2 / std::sqrt(5.0), -1 / std::sqrt(5.0), 0 } };
  frame.Up = { { frame.Right[1] * frame.Direction[2] - frame.Right[2] * frame.Direction[1],
                 frame.Right[2] * frame.Direction[0] - frame.Right[0] * frame.Direction[2],
                 frame.Right[0] * frame.Direction[1] - frame.Right[1] * frame.Direction[0] } };
  frame.Center = { { 1.0, -2.0, 0.5 } };
  frame.PixelSpacing = 0.9;
  frame.Width = 70;
  frame.Height = 64;
  EmptySpaceFootprint footprint;
  footprint.Compute(grid, volume.View, frame);
  long hits = 0, misses = 0;
  for (unsigned int row = 0; row < frame.Height; ++row)
  {
    for (unsigned int column = 0; column < frame.Width; ++column)
    {
      const Vector3d o = frame.RayOrigin(column, row);
      double first = HUGE_VAL, last = -HUGE_VAL;
      for (double t = -80.0; t < 80.0; t += 0.05)
      {
        double idx[3];
        bool inside = true;
        for (int i = 0; i < 3; ++i)
        {
          double p[3];
          for (int a = 0; a < 3; ++a)
          {
            p[a] = o[a] + t * frame.Direction[a];
          }
          idx[i] = volume.View.O[i] + volume.View.M[i][0] * p[0] + volume.View.M[i][1] * p[1] + volume.View.M[i][2] * p[2];
          inside = inside && idx[i] >= 0.0 && idx[i] <= static_cast<double>(volume.View.Size[i] - 1);
        }
        if (!inside)
        {
          continue;
        }
        Cell c;
        LocateCell(volume.View, idx, c);
        if (!grid.IsEmpty(c))
        {
          first = std::min(first, t);
          last = t;
        }
      }
      const double depth = footprint.Depth(column, row);
      const double exit = footprint.Exit(column, row);
      if (first < HUGE_VAL)
      {
        ++hits;
        ASSERT_LE(depth, first) << column << "," << row;
        ASSERT_GE(exit, last) << column << "," << row; // rays stop at the exit, never before a visible block
        // The sample bounds keep the visible samples (t0 = -80, step 0.05 here).
        const long k = static_cast<long>(std::lround((last + 80.0) / 0.05));
        ASSERT_GE(footprint.LastSample(column, row, -80.0, 20.0, 4000), k) << column << "," << row;
      }
      misses += depth < HUGE_VAL ? 0 : 1;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100); // rays beside every visible block start nowhere
}

namespace
{
/** An orthonormal frame of w x h pixels looking along `direction` at `center`. */
CameraFrame
FrameAlong(const Vector3d & direction, const Vector3d & center, double spacing, unsigned int w, unsigned int h)
{
  CameraFrame frame;
  const double n = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  frame.Direction = { { direction[0] / n, direction[1] / n, direction[2] / n } };
  // Right: perpendicular to the direction, from whichever axis is least aligned with it.
  int least = 0;
  for (int a = 1; a < 3; ++a)
  {
    least = std::abs(frame.Direction[a]) < std::abs(frame.Direction[least]) ? a : least;
  }
  Vector3d e{ { 0, 0, 0 } };
  e[least] = 1.0;
  auto cross = [](const Vector3d & a, const Vector3d & b) {
    return Vector3d{ { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] } };
  };
  Vector3d r = cross(frame.Direction, e);
  const double rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  frame.Right = { { r[0] / rn, r[1] / rn, r[2] / rn } };
  frame.Up = cross(frame.Right, frame.Direction);
  frame.Center = center;
  frame.PixelSpacing = spacing;
  frame.Width = w;
  frame.Height = h;
  return frame;
}

/** A ball of ones (radius r voxels, centre c) in a volume of zeros. */
std::vector<float>
Ball(long nx, long ny, long nz, const double c[3], double r)
{
  std::vector<float> voxels(static_cast<std::size_t>(nx * ny * nz), 0.0f);
  for (long z = 0; z < nz; ++z)
    for (long y = 0; y < ny; ++y)
      for (long x = 0; x < nx; ++x)
      {
        const double dx = x - c[0], dy = y - c[1], dz = z - c[2];
        voxels[static_cast<std::size_t>(x + nx * (y + ny * z))] = dx * dx + dy * dy + dz * dz <= r * r ? 1.0f : 0.0f;
      }
  return voxels;
}
} // namespace

// With cell grids, the depth comes from the visible cells with an invisible neighbour behind
// them: it must still never be later than where a ray first meets a visible cell of either grid
// (found exactly, by a slab test against every visible cell), for index directions of all 26 sign
// patterns (the steps between a ray's cells have those signs, or none), with visible cells on the
// domain's faces (their missing neighbours, and offsets that wrap into the next row). It must
// also be tighter than the blocks' depth, the same on two threads as on one and four cells at a
// time as one by one; the exit (from the blocks with an empty neighbour ahead) never earlier than
// where the last visible cell ends.
TEST(EmptySpaceFootprint, SurfaceCellsNeverStartARayAfterItsFirstVisibleCellAndStartItCloser)
{
  const long nx = 31, ny = 27, nz = 29;
  // One ball inside, one cut by the faces x = 0, y = ny - 1 and z = 0, one by z = nz - 1.
  const double c1[3] = { 12.3, 13.1, 14.2 }, c2[3] = { 1.5, 24.8, 1.2 }, c3[3] = { 24.0, 6.5, 27.4 };
  std::vector<float> a = Ball(nx, ny, nz, c1, 7.6), b = Ball(nx, ny, nz, c2, 4.3);
  const std::vector<float> third = Ball(nx, ny, nz, c3, 3.9);
  for (std::size_t i = 0; i < b.size(); ++i)
  {
    b[i] = std::max(b[i], third[i]);
  }
  VolumeView va = ContiguousView(a, nx, ny, nz), vb = ContiguousView(b, nx, ny, nz);
  // idx = M p + O: a rotation about z by 20 degrees with spacings 1.2, 0.9 and 1.0 mm.
  const double c20 = std::cos(M_PI / 9), s20 = std::sin(M_PI / 9);
  const double spacing[3] = { 1.2, 0.9, 1.0 };
  const double rot[3][3] = { { c20, s20, 0 }, { -s20, c20, 0 }, { 0, 0, 1 } };
  for (VolumeView * v : { &va, &vb })
  {
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
      {
        v->M[i][j] = rot[i][j] / spacing[i];
      }
      v->O[i] = 0.5 * static_cast<double>(v->Size[i] - 1);
    }
  }
  EmptySpaceGrid ga, gb, pair;
  ga.Build(va);
  gb.Build(vb);
  ga.Classify(OpaqueAboveHalf(), va);
  gb.Classify(OpaqueAboveHalf(), vb);
  pair.Combine(ga, gb);
  // The visible cells' first voxels, for the exact reference.
  std::vector<std::array<long, 3>> visible;
  bool onFace = false;
  for (long z = 0; z < nz - 1; ++z)
    for (long y = 0; y < ny - 1; ++y)
      for (long x = 0; x < nx - 1; ++x)
      {
        const double idx[3] = { x + 0.5, y + 0.5, z + 0.5 };
        Cell c;
        LocateCell(va, idx, c);
        if ((!ga.IsEmpty(c) && ga.IsCellVisible(c)) || (!gb.IsEmpty(c) && gb.IsCellVisible(c)))
        {
          visible.push_back({ { x, y, z } });
          onFace = onFace || x == 0 || y == ny - 2 || z == nz - 2;
        }
      }
  ASSERT_TRUE(onFace) << "the construction no longer puts visible cells on the faces";
  double cellGap = 0.0, blockGap = 0.0;
  long hits = 0;
  int patterns = 0;
  for (int sz = -1; sz <= 1; ++sz)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sx = -1; sx <= 1; ++sx)
      {
        if (!sx && !sy && !sz)
        {
          continue;
        }
        // The world direction whose index direction has these signs: M^-1 = R^T diag(spacing).
        const double d[3] = { sx * 1.0, sy * 0.7, sz * 0.45 };
        Vector3d direction{ { 0, 0, 0 } };
        for (int j = 0; j < 3; ++j)
        {
          for (int i = 0; i < 3; ++i)
          {
            direction[j] += rot[i][j] * spacing[i] * d[i];
          }
        }
        const CameraFrame frame = FrameAlong(direction, { { 0.7, -0.4, 0.3 } }, 0.9, 40, 40);
        double id[3];
        for (int i = 0; i < 3; ++i)
        {
          id[i] = va.M[i][0] * frame.Direction[0] + va.M[i][1] * frame.Direction[1] + va.M[i][2] * frame.Direction[2];
        }
        // A zero of the pattern is exact along z and within rounding along x and y (the rays then
        // run nearly parallel to those faces, the hardest case for the signs).
        const int signs[3] = { sx, sy, sz };
        for (int i = 0; i < 3; ++i)
        {
          if (signs[i])
          {
            ASSERT_EQ(id[i] > 0 ? 1 : -1, signs[i]);
          }
          else
          {
            ASSERT_LT(std::abs(id[i]), 1e-12);
          }
        }
        ++patterns;
        EmptySpaceFootprint cells, threads, blocks, scalar;
        blocks.Compute(pair, va, frame);
        // A classification's first frame keeps the blocks' depths; the second uses the cells.
        cells.Compute(pair, va, frame, &ga, &gb);
        ASSERT_EQ(cells.GetNumberOfSurfaceCells(), 0u);
        ASSERT_EQ(cells.Depth(7, 9), blocks.Depth(7, 9));
        cells.Compute(pair, va, frame, &ga, &gb);
        threads.Compute(pair, va, frame, &ga, &gb, true);
        threads.Compute(pair, va, frame, &ga, &gb, true);
        // The cells one at a time (without AVX2 all of them are).
        scalar.Compute(pair, va, frame, &ga, &gb, false, false);
        scalar.Compute(pair, va, frame, &ga, &gb, false, false);
        // Enough cells for both threads' shares of the splat (chunks of 256).
        ASSERT_GT(cells.GetNumberOfSurfaceCells(), 1024u);
        {
          // Zoomed in, a cell's rectangle is several times four pixels wide, and it meets the
          // picture's last row and column: four cells at a time still give the same depths.
          const CameraFrame zoomed = FrameAlong(direction, { { 0.7, -0.4, 0.3 } }, 0.17, 61, 47);
          EmptySpaceFootprint four, one;
          for (int twice = 0; twice < 2; ++twice)
          {
            four.Compute(pair, va, zoomed, &ga, &gb, true);
            one.Compute(pair, va, zoomed, &ga, &gb, false, false);
          }
          long met = 0, metOnLastColumn = 0, metOnLastRow = 0;
          for (unsigned int row = 0; row < zoomed.Height; ++row)
          {
            for (unsigned int column = 0; column < zoomed.Width; ++column)
            {
              ASSERT_EQ(four.Depth(column, row), one.Depth(column, row)) << column << "," << row;
              const long m = four.Meets(column, row) ? 1 : 0;
              met += m;
              metOnLastColumn += column + 1 == zoomed.Width ? m : 0;
              metOnLastRow += row + 1 == zoomed.Height ? m : 0;
            }
          }
          ASSERT_GT(met, 100);
          ASSERT_GT(metOnLastColumn, 0);
          ASSERT_GT(metOnLastRow, 0);
        }
        for (unsigned int row = 0; row < frame.Height; ++row)
        {
          for (unsigned int column = 0; column < frame.Width; ++column)
          {
            const Vector3d o = frame.RayOrigin(column, row);
            double ia[3];
            for (int i = 0; i < 3; ++i)
            {
              ia[i] = va.O[i] + va.M[i][0] * o[0] + va.M[i][1] * o[1] + va.M[i][2] * o[2];
            }
            // Where the ray enters the first visible cell's closed box, and leaves the last one:
            // slabs per axis.
            double first = HUGE_VAL, last = -HUGE_VAL;
            for (const auto & cell : visible)
            {
              double enter = -HUGE_VAL, leave = HUGE_VAL;
              for (int i = 0; i < 3 && enter <= leave; ++i)
              {
                const double lo = static_cast<double>(cell[i]), hi = lo + 1.0;
                if (id[i] == 0.0)
                {
                  enter = ia[i] >= lo && ia[i] <= hi ? enter : HUGE_VAL;
                  continue;
                }
                const double t0 = (lo - ia[i]) / id[i], t1 = (hi - ia[i]) / id[i];
                enter = std::max(enter, std::min(t0, t1));
                leave = std::min(leave, std::max(t0, t1));
              }
              first = enter <= leave ? std::min(first, enter) : first;
              last = enter <= leave ? std::max(last, leave) : last;
            }
            const double depth = cells.Depth(column, row);
            ASSERT_EQ(threads.Depth(column, row), depth);
            ASSERT_EQ(scalar.Depth(column, row), depth) << column << "," << row;
            ASSERT_EQ(threads.Exit(column, row), cells.Exit(column, row));
            ASSERT_EQ(cells.Exit(column, row), blocks.Exit(column, row)); // exits stay the blocks'
            if (first < HUGE_VAL)
            {
              ASSERT_LE(depth, first) << column << "," << row << " index signs " << sx << "," << sy << "," << sz;
              ASSERT_LE(blocks.Depth(column, row), first);
              // Only the blocks with an empty neighbour ahead give exits: still never before the
              // last visible cell is left.
              ASSERT_GE(cells.Exit(column, row), last) << column << "," << row << " index signs " << sx << ","
                                                       << sy << "," << sz;
              ++hits;
              cellGap += first - depth;
              blockGap += first - blocks.Depth(column, row);
            }
          }
        }
      }
  EXPECT_EQ(patterns, 26);
  ASSERT_GT(hits, 5000);
  // A cell is about a millimetre across here, a block four.
  EXPECT_LT(cellGap / hits, 1.5);
  EXPECT_LT(cellGap, 0.5 * blockGap);
}

// Noise makes nearly every visible cell a surface cell: past one per 16 voxels the list would
// cost more than it saves, and the footprint keeps the blocks' depths.
TEST(EmptySpaceFootprint, NoisyVolumesKeepTheBlocksDepths)
{
  const long n = 24;
  std::vector<float> voxels(static_cast<std::size_t>(n * n * n));
  std::mt19937 rng(5);
  for (float & x : voxels)
  {
    x = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng) < 0.3f ? 1.0f : 0.0f;
  }
  const VolumeView view = ContiguousView(voxels, n, n, n);
  EmptySpaceGrid grid;
  grid.Build(view);
  grid.Classify(OpaqueAboveHalf(), view);
  const CameraFrame frame = FrameAlong({ { 0.3, -1, 0.4 } }, { { 11.5, 11.5, 11.5 } }, 0.7, 40, 40);
  EmptySpaceFootprint cells, blocks;
  cells.Compute(grid, view, frame, &grid);
  cells.Compute(grid, view, frame, &grid); // the second frame would use cells
  blocks.Compute(grid, view, frame);
  EXPECT_EQ(cells.GetNumberOfSurfaceCells(), 0u);
  for (unsigned int row = 0; row < frame.Height; ++row)
  {
    for (unsigned int column = 0; column < frame.Width; ++column)
    {
      ASSERT_EQ(cells.Depth(column, row), blocks.Depth(column, row));
    }
  }
}

// A dependent on its own grid, in the reference's layout (MapFrom, its blocks on the first call, its
// cells too on the second): every sample of the dependent with an opacity above 0 lies in a
// visible cell and block of the layout, for a dependent coarser
// than the layout (turned, scaled, shifted, partly outside) and one finer than it, with several
// zero runs and non-finite voxels; the coarse one's layout cells are finer than its own cells.
TEST(EmptySpaceGrid, MappedCellsHoldEverySampleOfTheDependentWithOpacityAboveZero)
{
  auto f = TwoOpaqueRanges();
  ClassificationTable table;
  table.Build(*f, PhongParameters(), 0.5);

  const long nx = 19, ny = 17, nz = 15;
  std::vector<float> voxels(static_cast<std::size_t>(nx * ny * nz));
  for (long z = 0; z < nz; ++z)
    for (long y = 0; y < ny; ++y)
      for (long x = 0; x < nx; ++x)
      {
        const double v = 0.5 + 1.5 * std::sin(0.41 * x + 0.3) * std::cos(0.33 * y + 1.1) * std::sin(0.29 * z + 2.0);
        voxels[static_cast<std::size_t>(x + nx * (y + ny * z))] = static_cast<float>(v);
      }
  voxels[400] = std::numeric_limits<float>::quiet_NaN();
  voxels[2000] = std::numeric_limits<float>::infinity();
  const VolumeView dependent = ContiguousView(voxels, nx, ny, nz);
  EmptySpaceGrid own;
  own.Build(dependent);
  own.Classify(table, dependent);

  const std::vector<float> none(static_cast<std::size_t>(43 * 37 * 31), 0.0f);
  const VolumeView layout = ContiguousView(none, 43, 37, 31);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double scale : { 0.47, 2.3 })
  {
    // q = scale R p + offset: turned about two axes.
    const double a = 0.4, b = -0.25;
    const double r[3][3] = { { std::cos(a), -std::sin(a) * std::cos(b), std::sin(a) * std::sin(b) },
                             { std::sin(a), std::cos(a) * std::cos(b), -std::cos(a) * std::sin(b) },
                             { 0.0, std::sin(b), std::cos(b) } };
    double map[3][4];
    const double offset[3] = { 2.0, -3.0, 4.5 };
    for (int i = 0; i < 3; ++i)
    {
      for (int j = 0; j < 3; ++j)
        map[i][j] = scale * r[i][j];
      map[i][3] = scale < 1.0 ? offset[i] : offset[i] - 20.0;
    }
    EmptySpaceGrid mapped;
    for (int call = 0; call < 2; ++call) // the blocks only, then the cells too
    {
      mapped.MapFrom(own, dependent, layout, map, table);
      ASSERT_EQ(mapped.HasFineCells(), call == 1);
      long visibleSamples = 0, clearCells = 0, finerThanOwn = 0;
      for (long z = 0; z <= layout.Hi[2]; ++z)
        for (long y = 0; y <= layout.Hi[1]; ++y)
          for (long x = 0; x <= layout.Hi[0]; ++x)
          {
            const double corner[3] = { static_cast<double>(x), static_cast<double>(y), static_cast<double>(z) };
            Cell layoutCell;
            LocateCell(layout, corner, layoutCell);
            const bool visible = mapped.IsCellVisible(layoutCell);
            clearCells += visible ? 0 : 1;
            for (int i = 0; i < 14; ++i)
            {
              double p[3];
              for (int axis = 0; axis < 3; ++axis)
              {
                p[axis] = corner[axis] + (i < 8 ? ((i >> axis) & 1) : u(rng));
              }
              double q[3];
              bool inside = true;
              for (int k = 0; k < 3; ++k)
              {
                q[k] = map[k][0] * p[0] + map[k][1] * p[1] + map[k][2] * p[2] + map[k][3];
                inside = inside && q[k] >= 0.0 && q[k] <= static_cast<double>(dependent.Size[k] - 1);
              }
              if (!inside)
              {
                continue;
              }
              Cell s;
              LocateCell(dependent, q, s);
              const float value = Trilinear(dependent.Data, s);
              unsigned int index;
              float fraction;
              if (SampleAlpha(table, value, true, 0.5, index, fraction) > 0.0f)
              {
                ++visibleSamples;
                ASSERT_TRUE(visible) << "layout cell " << x << "," << y << "," << z << ", scale " << scale;
                ASSERT_FALSE(mapped.IsEmpty(layoutCell));
              }
              finerThanOwn += !visible && own.IsCellVisible(s) ? 1 : 0;
            }
          }
      EXPECT_GT(visibleSamples, 1000) << scale;
      EXPECT_GT(clearCells, 1000) << scale;
      if (scale < 1.0 && call == 1)
      {
        EXPECT_GT(finerThanOwn, 100); // samples in visible cells of its own, but transparent parts of them
      }
    }
  }
}
