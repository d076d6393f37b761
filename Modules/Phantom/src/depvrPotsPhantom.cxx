#include "depvrPotsPhantom.h"

#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
constexpr double kPotCenterX = 28.0;
constexpr double kPotRadius = 18.0;
constexpr double kPotWall = 4.0;
constexpr double kPotBottom = -26.0;
constexpr double kPotTop = 26.0;
constexpr double kTubeRadius = 3.0;
constexpr double kTubeGridY = 36.0;
constexpr double kSourceHalf = 5.0;

/** Signed distance to a capped cylinder along z: radial distance r from the axis. */
double
CappedCylinder(double r, double z, double radius, double z0, double z1)
{
  const double dr = r - radius;
  const double dz = std::max(z0 - z, z - z1);
  const double outside = std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return outside + std::min(std::max(dr, dz), 0.0);
}

double
PotDistance(double x, double y, double z)
{
  double best = HUGE_VAL;
  for (double cx : { -kPotCenterX, kPotCenterX })
  {
    const double r = std::hypot(x - cx, y);
    const double outer = CappedCylinder(r, z, kPotRadius, kPotBottom, kPotTop);
    // The cavity reaches past the top: the pot is open there.
    const double inner = CappedCylinder(r, z, kPotRadius - kPotWall, kPotBottom + kPotWall, kPotTop + 10.0);
    best = std::min(best, std::max(outer, -inner));
  }
  return best;
}

double
TubeDistance(double x, double y, double z)
{
  double best = HUGE_VAL;
  for (double ty : { -kTubeGridY, kTubeGridY })
  {
    for (double tx : { -56.0, -28.0, 0.0, 28.0, 56.0 })
    {
      best = std::min(best, CappedCylinder(std::hypot(x - tx, y - ty), z, kTubeRadius, -40.0, 40.0));
    }
    for (double tz : { -30.0, 0.0, 30.0 })
    {
      // Along x: the "radial" distance is in the y-z plane.
      best = std::min(best, CappedCylinder(std::hypot(y - ty, z - tz), x, kTubeRadius, -60.0, 60.0));
    }
  }
  return best;
}

double
Coverage(double distance, double width)
{
  return std::clamp(0.5 - distance / width, 0.0, 1.0);
}

struct Grid
{
  unsigned int N;
  double Spacing;
  double Origin; // centre of voxel 0 on every axis
  std::vector<float> Density;
  std::vector<float> T;
  std::vector<unsigned char> Fixed;
  // Conductivity of the face towards +x, +y, +z of each cell, and 1 / (sum of a cell's faces).
  std::vector<float> FaceX, FaceY, FaceZ, InverseSum;

  double
  Coordinate(unsigned int i) const
  {
    return Origin + Spacing * i;
  }
  std::size_t
  At(unsigned int x, unsigned int y, unsigned int z) const
  {
    return x + static_cast<std::size_t>(N) * (y + static_cast<std::size_t>(N) * z);
  }
};

Grid
MakeGrid(unsigned int n)
{
  Grid g;
  g.N = n;
  g.Spacing = PotsPhantom::kExtentMm / n;
  g.Origin = -0.5 * PotsPhantom::kExtentMm + 0.5 * g.Spacing;
  const std::size_t count = static_cast<std::size_t>(n) * n * n;
  g.Density.resize(count);
  g.T.assign(count, 0.0f);
  g.Fixed.assign(count, 0);
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0, n,
    [&g, n](itk::SizeValueType z) {
      for (unsigned int y = 0; y < n; ++y)
      {
        for (unsigned int x = 0; x < n; ++x)
        {
          const double px = g.Coordinate(x), py = g.Coordinate(y), pz = g.Coordinate(static_cast<unsigned int>(z));
          const std::size_t at = g.At(x, y, static_cast<unsigned int>(z));
          g.Density[at] = static_cast<float>(PotsPhantom::Density(px, py, pz, g.Spacing));
          const bool boundary = x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1;
          if (boundary)
          {
            g.Fixed[at] = 1;
            g.T[at] = 0.0f;
          }
          else if (PotsPhantom::InSource(px, py, pz))
          {
            g.Fixed[at] = 1;
            g.T[at] = 1.0f;
          }
        }
      }
    },
    nullptr);
  return g;
}

double
Conductivity(const Grid & g, std::size_t at)
{
  return std::max(static_cast<double>(g.Density[at]), PotsPhantom::kMinimumConductivity);
}

/** Harmonic mean: the conductivity of a face between two cells in series. */
double
Face(double a, double b)
{
  return 2.0 * a * b / (a + b);
}

/** Precomputes face conductivities, so a sweep is multiply-adds only. */
void
ComputeFaces(Grid & g)
{
  const unsigned int n = g.N;
  const std::size_t count = g.Density.size();
  const std::size_t sy = n, sz = static_cast<std::size_t>(n) * n;
  g.FaceX.assign(count, 0.0f);
  g.FaceY.assign(count, 0.0f);
  g.FaceZ.assign(count, 0.0f);
  g.InverseSum.assign(count, 0.0f);
  for (unsigned int z = 0; z < n; ++z)
    for (unsigned int y = 0; y < n; ++y)
      for (unsigned int x = 0; x < n; ++x)
      {
        const std::size_t at = g.At(x, y, z);
        const double k = Conductivity(g, at);
        if (x + 1 < n)
          g.FaceX[at] = static_cast<float>(Face(k, Conductivity(g, at + 1)));
        if (y + 1 < n)
          g.FaceY[at] = static_cast<float>(Face(k, Conductivity(g, at + sy)));
        if (z + 1 < n)
          g.FaceZ[at] = static_cast<float>(Face(k, Conductivity(g, at + sz)));
      }
  for (unsigned int z = 1; z + 1 < n; ++z)
    for (unsigned int y = 1; y + 1 < n; ++y)
      for (unsigned int x = 1; x + 1 < n; ++x)
      {
        const std::size_t at = g.At(x, y, z);
        const double sum = static_cast<double>(g.FaceX[at]) + g.FaceX[at - 1] + g.FaceY[at] + g.FaceY[at - sy] +
                           g.FaceZ[at] + g.FaceZ[at - sz];
        g.InverseSum[at] = static_cast<float>(1.0 / sum);
      }
}

/** Sum over a cell's faces of conductivity x neighbour temperature. */
inline double
Flux(const Grid & g, std::size_t at, std::size_t sy, std::size_t sz)
{
  const float * t = g.T.data();
  return static_cast<double>(g.FaceX[at]) * t[at + 1] + static_cast<double>(g.FaceX[at - 1]) * t[at - 1] +
         static_cast<double>(g.FaceY[at]) * t[at + sy] + static_cast<double>(g.FaceY[at - sy]) * t[at - sy] +
         static_cast<double>(g.FaceZ[at]) * t[at + sz] + static_cast<double>(g.FaceZ[at - sz]) * t[at - sz];
}

/** One colour of a red-black SOR sweep, in place. */
void
Sweep(Grid & g, unsigned int colour, double omega, itk::MultiThreaderBase * threader)
{
  const unsigned int n = g.N;
  const std::size_t sy = n, sz = static_cast<std::size_t>(n) * n;
  threader->ParallelizeArray(
    1, n - 1,
    [&, colour](itk::SizeValueType zz) {
      const unsigned int z = static_cast<unsigned int>(zz);
      for (unsigned int y = 1; y + 1 < n; ++y)
      {
        for (unsigned int x = 1 + ((y + z + 1 + colour) & 1u); x + 1 < n; x += 2)
        {
          const std::size_t at = g.At(x, y, z);
          if (g.Fixed[at])
          {
            continue;
          }
          const double gs = Flux(g, at, sy, sz) * g.InverseSum[at];
          g.T[at] = static_cast<float>(g.T[at] + omega * (gs - g.T[at]));
        }
      }
    },
    nullptr);
}

/** L2 norm of the discrete equation's residual over the free cells. */
double
ResidualNorm(const Grid & g)
{
  const unsigned int n = g.N;
  const std::size_t sy = n, sz = static_cast<std::size_t>(n) * n;
  double sum = 0.0;
  for (unsigned int z = 1; z + 1 < n; ++z)
    for (unsigned int y = 1; y + 1 < n; ++y)
      for (unsigned int x = 1; x + 1 < n; ++x)
      {
        const std::size_t at = g.At(x, y, z);
        if (g.Fixed[at])
        {
          continue;
        }
        const double r = Flux(g, at, sy, sz) - static_cast<double>(g.T[at]) / g.InverseSum[at];
        sum += r * r;
      }
  return std::sqrt(sum);
}

/** Initial guess on a finer grid: trilinear interpolation of the coarse solution. */
void
Prolong(const Grid & coarse, Grid & fine)
{
  const unsigned int n = fine.N;
  for (unsigned int z = 0; z < n; ++z)
  {
    for (unsigned int y = 0; y < n; ++y)
    {
      for (unsigned int x = 0; x < n; ++x)
      {
        const std::size_t at = fine.At(x, y, z);
        if (fine.Fixed[at])
        {
          continue;
        }
        const unsigned int p[3] = { x, y, z };
        unsigned int i0[3];
        double f[3];
        for (int a = 0; a < 3; ++a)
        {
          const double c = (fine.Coordinate(p[a]) - coarse.Origin) / coarse.Spacing;
          const double cl = std::clamp(c, 0.0, coarse.N - 1.000001);
          i0[a] = static_cast<unsigned int>(cl);
          f[a] = cl - i0[a];
        }
        double v = 0.0;
        for (unsigned int corner = 0; corner < 8; ++corner)
        {
          double w = 1.0;
          unsigned int q[3];
          for (int a = 0; a < 3; ++a)
          {
            const bool up = (corner >> a) & 1u;
            q[a] = i0[a] + (up ? 1 : 0);
            w *= up ? f[a] : 1.0 - f[a];
          }
          v += w * coarse.T[coarse.At(q[0], q[1], q[2])];
        }
        fine.T[at] = static_cast<float>(v);
      }
    }
  }
}

VolumeType::Pointer
ToVolume(const Grid & g, const std::vector<float> & values)
{
  auto image = VolumeType::New();
  VolumeType::RegionType region;
  VolumeType::SizeType size;
  size.Fill(g.N);
  region.SetSize(size);
  image->SetRegions(region);
  image->SetSpacing(g.Spacing);
  VolumeType::PointType origin;
  origin.Fill(g.Origin);
  image->SetOrigin(origin);
  image->Allocate();
  std::copy(values.begin(), values.end(), image->GetBufferPointer());
  return image;
}
} // namespace

double
PotsPhantom::Density(double x, double y, double z, double width)
{
  const double pot = kPotValue * Coverage(PotDistance(x, y, z), width);
  const double tube = kTubeValue * Coverage(TubeDistance(x, y, z), width);
  return std::max(pot, tube);
}

bool
PotsPhantom::InSource(double x, double y, double z)
{
  for (double cx : { -kPotCenterX, kPotCenterX })
  {
    if (std::abs(x - cx) <= kSourceHalf && std::abs(y) <= kSourceHalf && std::abs(z) <= kSourceHalf)
    {
      return true;
    }
  }
  return false;
}

void
PotsPhantom::Generate()
{
  if (m_Size < 8)
  {
    itkExceptionMacro("phantom size must be at least 8, got " << m_Size);
  }
  auto threader = itk::MultiThreaderBase::New();
  std::vector<unsigned int> sizes;
  for (unsigned int n = m_Size; n >= 8 && sizes.size() < 3; n /= 2)
  {
    sizes.insert(sizes.begin(), n);
  }
  m_Iterations.clear();
  Grid previous;
  bool havePrevious = false;
  for (unsigned int n : sizes)
  {
    Grid g = MakeGrid(n);
    ComputeFaces(g);
    if (havePrevious)
    {
      Prolong(previous, g);
    }
    // Optimal SOR factor of the constant-coefficient Laplacian on n points.
    const double omega = 2.0 / (1.0 + std::sin(3.14159265358979 / n));
    Grid zero = g;
    std::fill(zero.T.begin(), zero.T.end(), 0.0f);
    for (std::size_t i = 0; i < zero.T.size(); ++i)
    {
      zero.T[i] = zero.Fixed[i] ? g.T[i] : 0.0f;
    }
    const double initial = std::max(ResidualNorm(zero), 1e-30);
    unsigned int it = 0;
    double relative = ResidualNorm(g) / initial;
    while (relative > m_Tolerance && it < m_MaximumIterations)
    {
      for (unsigned int k = 0; k < 10 && it < m_MaximumIterations; ++k, ++it)
      {
        Sweep(g, 0, omega, threader);
        Sweep(g, 1, omega, threader);
      }
      relative = ResidualNorm(g) / initial;
    }
    m_Iterations.push_back(it);
    m_FinalResidual = relative;
    previous = std::move(g);
    havePrevious = true;
  }
  m_Reference = ToVolume(previous, previous.Density);
  m_Dependent = ToVolume(previous, previous.T);
  this->Modified();
}

void
PotsPhantom::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << m_Size << '\n' << indent << "Tolerance: " << m_Tolerance << '\n';
}

} // namespace depvr
