#include "depvrGroundTruthRenderer.h"
#include "depvrVolumeStatistics.h"

#include "depvrClassificationTable.h"
#include "itkMultiThreaderBase.h"
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
itk::ContinuousIndex<double, 3>
IndexOf(const VolumeType * image, const Vector3d & p)
{
  VolumeType::PointType q;
  q[0] = p[0];
  q[1] = p[1];
  q[2] = p[2];
  itk::ContinuousIndex<double, 3> c;
  image->TransformPhysicalPointToContinuousIndex(q, c);
  return c;
}

bool
Inside(const VolumeType * image, const itk::ContinuousIndex<double, 3> & c)
{
  const auto n = image->GetLargestPossibleRegion().GetSize();
  for (int a = 0; a < 3; ++a)
  {
    if (c[a] < -1e-9 || c[a] > static_cast<double>(n[a]) - 1 + 1e-9)
    {
      return false;
    }
  }
  return true;
}

/** Plain trilinear interpolation in double of values v(index) at a continuous index. */
template <typename TGet>
double
Interpolate(const VolumeType * image, itk::ContinuousIndex<double, 3> c, TGet get)
{
  const auto n = image->GetLargestPossibleRegion().GetSize();
  long i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a)
  {
    const double x = std::clamp(c[a], 0.0, static_cast<double>(n[a] - 1));
    i0[a] = std::min<long>(static_cast<long>(std::floor(x)), std::max<long>(0, static_cast<long>(n[a]) - 2));
    f[a] = n[a] > 1 ? x - static_cast<double>(i0[a]) : 0.0;
  }
  double v = 0.0;
  for (int corner = 0; corner < 8; ++corner)
  {
    double w = 1.0;
    long q[3];
    for (int a = 0; a < 3; ++a)
    {
      const bool up = (corner >> a) & 1;
      q[a] = std::min<long>(i0[a] + (up ? 1 : 0), static_cast<long>(n[a]) - 1);
      w *= up ? f[a] : 1.0 - f[a];
    }
    if (w != 0.0)
    {
      v += w * get(q);
    }
  }
  return v;
}

double
Correct(double alpha, double w)
{
  alpha = ClassificationTable::EffectiveOpacity(alpha); // the renderer's floor, part of the model
  return alpha >= 1.0 ? (w > 0 ? 1.0 : 0.0) : 1.0 - std::pow(1.0 - alpha, w);
}

double
Weight(long k, long last, double length, double step)
{
  if (last == 0)
    return length;
  if (k == 0)
    return step / 2;
  if (k == last)
    return step / 2 + (length - static_cast<double>(last) * step);
  return step;
}

/** Entry and exit of p(t) = o + t d in the box of voxel centres, by ITK's index mapping. */
bool
Clip(const VolumeType * image, const Vector3d & o, const Vector3d & d, double & t0, double & t1)
{
  const auto a = IndexOf(image, o);
  const auto b1 = IndexOf(image, { { o[0] + d[0], o[1] + d[1], o[2] + d[2] } });
  const auto n = image->GetLargestPossibleRegion().GetSize();
  t0 = -1e300;
  t1 = 1e300;
  for (int k = 0; k < 3; ++k)
  {
    const double b = b1[k] - a[k];
    const double hi = static_cast<double>(n[k]) - 1;
    if (std::abs(b) < 1e-300)
    {
      if (a[k] < -1e-9 || a[k] > hi + 1e-9)
        return false;
      continue;
    }
    // The exact faces: samples on them then pass Inside's tolerance.
    double ta = (0.0 - a[k]) / b, tb = (hi - a[k]) / b;
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

std::array<double, 3>
Shade(const Classification & c, const std::array<double, 3> & g, const Vector3d & d, double flat)
{
  const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  std::array<double, 3> rgb;
  if (!(len > flat) || !(len > 0.0) || !(len < HUGE_VAL))
  {
    for (int k = 0; k < 3; ++k)
      rgb[k] = std::min(1.0, c.Ambient[k] + c.Diffuse[k]);
    return rgb;
  }
  // n = -g/|g| and the light and eye at the camera, l = -d.
  const double ndotl = std::max(0.0, (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / len);
  const double spec = ndotl > 0 ? std::pow(ndotl, c.Exponent) : 0.0;
  for (int k = 0; k < 3; ++k)
    rgb[k] = std::min(1.0, c.Ambient[k] + c.Diffuse[k] * ndotl + c.Specular[k] * spec);
  return rgb;
}
} // namespace

GroundTruthRenderer::GroundTruthRenderer(const VolumeType * reference, const VolumeType * dependent,
                                         const TransferFunction * refTF, const TransferFunction * depTF,
                                         const CameraFrame & frame, const Settings & settings,
                                         const TransformType * transform)
  : m_Reference(reference)
  , m_Dependent(dependent)
  , m_RefTF(refTF)
  , m_DepTF(depTF)
  , m_Frame(frame)
  , m_Settings(settings)
  , m_Transform(transform)
{
  if (settings.Shading)
  {
    ComputeGradients();
    m_Flat = FlatGradientThreshold(reference);
  }
}

double
GroundTruthRenderer::ValueAt(const VolumeType * image, const Vector3d & p) const
{
  return Interpolate(image, IndexOf(image, p), [image](const long q[3]) {
    VolumeType::IndexType i{ { q[0], q[1], q[2] } };
    return static_cast<double>(image->GetPixel(i));
  });
}

void
GroundTruthRenderer::ComputeGradients()
{
  const auto n = m_Reference->GetLargestPossibleRegion().GetSize();
  m_Gradient.assign(3 * n[0] * n[1] * n[2], 0.0);
  const auto sp = m_Reference->GetSpacing();
  const auto inverse = m_Reference->GetDirection().GetInverse();
  for (unsigned z = 0; z < n[2]; ++z)
    for (unsigned y = 0; y < n[1]; ++y)
      for (unsigned x = 0; x < n[0]; ++x)
      {
        const long idx[3] = { x, y, z };
        double gi[3];
        for (int a = 0; a < 3; ++a)
        {
          VolumeType::IndexType lo{ { idx[0], idx[1], idx[2] } }, hi = lo;
          if (n[a] < 2)
          {
            gi[a] = 0;
            continue;
          }
          lo[a] = std::max<long>(0, idx[a] - 1);
          hi[a] = std::min<long>(static_cast<long>(n[a]) - 1, idx[a] + 1);
          gi[a] = (double(m_Reference->GetPixel(hi)) - double(m_Reference->GetPixel(lo))) / double(hi[a] - lo[a]) /
                  sp[a];
        }
        // d/dp of f(index(p)), index(p) = S^-1 D^-1 (p - o): gradient = D^-T S^-1 grad_index.
        for (int r = 0; r < 3; ++r)
          m_Gradient[3 * (x + n[0] * (y + n[1] * z)) + r] =
            inverse(0, r) * gi[0] + inverse(1, r) * gi[1] + inverse(2, r) * gi[2];
      }
}

std::array<double, 3>
GroundTruthRenderer::GradientAt(const Vector3d & p) const
{
  const auto n = m_Reference->GetLargestPossibleRegion().GetSize();
  std::array<double, 3> g{};
  for (int r = 0; r < 3; ++r)
  {
    g[r] = Interpolate(m_Reference, IndexOf(m_Reference, p), [&](const long q[3]) {
      return m_Gradient[3 * (q[0] + n[0] * (q[1] + n[1] * q[2])) + r];
    });
  }
  return g;
}

GroundTruthRenderer::Pixel
GroundTruthRenderer::Render(unsigned int column, unsigned int row) const
{
  Pixel out;
  const Vector3d o = m_Frame.RayOrigin(column, row);
  const Vector3d & d = m_Frame.Direction;
  double t0, t1;
  if (!Clip(m_Reference, o, d, t0, t1))
  {
    return out;
  }
  const double step = m_Settings.Step;
  const double length = t1 - t0;
  const long last = static_cast<long>(std::floor(length / step + 1e-9));
  long termination = -1;
  double A = 0, R = 0, G = 0, B = 0;
  for (long k = 0; k <= last; ++k)
  {
    const double t = t0 + static_cast<double>(k) * step;
    const Vector3d p{ { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] } };
    const double value = ValueAt(m_Reference, p);
    const Classification c = m_RefTF->Evaluate(value, m_Settings.Phong);
    // Non-finite samples (a NaN or Inf voxel in the stencil) are empty (docs/conventions.md).
    const double alpha = std::isfinite(value) ? Correct(c.Opacity, Weight(k, last, length, step)) : 0.0;
    if (alpha > 0)
    {
      const std::array<double, 3> rgb = m_Settings.Shading ? Shade(c, GradientAt(p), d, m_Flat) : c.Color;
      const double tr = (1 - A) * alpha;
      R += tr * rgb[0];
      G += tr * rgb[1];
      B += tr * rgb[2];
      A += tr;
    }
    if (termination < 0 && A >= m_Settings.Threshold)
    {
      termination = k;
      if (m_Settings.EarlyTermination)
        break;
    }
  }
  out.Reference = { { R, G, B, A } };
  if (termination >= 0)
    out.Depth = static_cast<double>(termination) * step;
  if (!m_Dependent || !m_DepTF)
    return out;
  const long end = (m_Settings.DepthLimit && termination >= 0) ? termination - 1 : last;
  double a = 0, r = 0, g = 0, b = 0;
  for (long k = 0; k <= end; ++k)
  {
    const double t = t0 + static_cast<double>(k) * step;
    Vector3d p{ { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] } };
    if (m_Transform)
    {
      TransformType::InputPointType q;
      q[0] = p[0], q[1] = p[1], q[2] = p[2];
      const auto m = m_Transform->TransformPoint(q);
      p = { { m[0], m[1], m[2] } };
    }
    if (!Inside(m_Dependent, IndexOf(m_Dependent, p)))
      continue;
    const double value = ValueAt(m_Dependent, p);
    if (!std::isfinite(value))
      continue;
    const Classification c = m_DepTF->Evaluate(value, m_Settings.Phong);
    const double alpha = Correct(c.Opacity, Weight(k, last, length, step));
    const double tr = (1 - a) * alpha;
    r += tr * c.Color[0];
    g += tr * c.Color[1];
    b += tr * c.Color[2];
    a += tr;
    if (m_Settings.EarlyTermination && a >= m_Settings.Threshold)
      break;
  }
  out.Dependent = { { r, g, b, a } };
  return out;
}

std::vector<GroundTruthRenderer::Pixel>
GroundTruthRenderer::RenderAll() const
{
  std::vector<Pixel> pixels(static_cast<std::size_t>(m_Frame.Width) * m_Frame.Height);
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0, m_Frame.Height,
    [&](itk::SizeValueType row) {
      for (unsigned int i = 0; i < m_Frame.Width; ++i)
        pixels[row * m_Frame.Width + i] = this->Render(i, static_cast<unsigned int>(row));
    },
    nullptr);
  return pixels;
}

} // namespace depvr
