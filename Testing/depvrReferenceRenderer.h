#ifndef depvrReferenceRenderer_h
#define depvrReferenceRenderer_h

// An independent, deliberately plain implementation of the optical model of DESIGN.md, in
// double precision: ITK's own interpolator, the transfer function evaluated directly (no
// table), no early termination but the defined one, no skipping. Tests compare the renderer
// against it; it shares with the renderer only the camera frame.

#include "depvrCamera.h"
#include "depvrImageTypes.h"
#include "depvrTransferFunction.h"
#include "itkLinearInterpolateImageFunction.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace depvr
{
namespace testing
{
struct ReferenceSettings
{
  double Step = 0.5;
  double Threshold = 0.97;
  bool Shading = false;
  bool DepthLimit = true;
  PhongParameters Phong;
};

struct ReferencePixel
{
  std::array<double, 4> Reference{ { 0, 0, 0, 0 } };
  std::array<double, 4> Dependent{ { 0, 0, 0, 0 } };
  double Depth = std::numeric_limits<double>::quiet_NaN();
};

class ReferenceRenderer
{
public:
  using Interpolator = itk::LinearInterpolateImageFunction<VolumeType, double>;

  ReferenceRenderer(const VolumeType * reference, const VolumeType * dependent, const TransferFunction * refTF,
                    const TransferFunction * depTF, const CameraFrame & frame, const ReferenceSettings & s)
    : m_Reference(reference)
    , m_Dependent(dependent)
    , m_RefTF(refTF)
    , m_DepTF(depTF)
    , m_Frame(frame)
    , m_Settings(s)
  {
    m_RefInterpolator = Interpolator::New();
    m_RefInterpolator->SetInputImage(reference);
    if (dependent)
    {
      m_DepInterpolator = Interpolator::New();
      m_DepInterpolator->SetInputImage(dependent);
    }
    if (s.Shading)
    {
      ComputeGradients();
    }
  }

  ReferencePixel
  Render(unsigned int column, unsigned int row) const
  {
    ReferencePixel out;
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
      const double w = Weight(k, last, length, step);
      const double t = t0 + k * step;
      const Vector3d p{ { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] } };
      const double v = ValueAt(m_Reference, m_RefInterpolator, p);
      const Classification c = m_RefTF->Evaluate(v, m_Settings.Phong);
      const double alpha = Correct(c.Opacity, w);
      std::array<double, 3> rgb = c.Color;
      if (m_Settings.Shading)
      {
        rgb = Shade(c, GradientAt(p), d);
      }
      const double tr = (1 - A) * alpha;
      R += tr * rgb[0];
      G += tr * rgb[1];
      B += tr * rgb[2];
      A += tr;
      if (A >= m_Settings.Threshold)
      {
        termination = k;
        break;
      }
    }
    out.Reference = { { R, G, B, A } };
    if (termination >= 0)
    {
      out.Depth = termination * step;
    }
    if (m_Dependent)
    {
      const long end = (m_Settings.DepthLimit && termination >= 0) ? termination - 1 : last;
      double a = 0, r = 0, g = 0, b = 0;
      for (long k = 0; k <= end; ++k)
      {
        const double t = t0 + k * step;
        const Vector3d p{ { o[0] + t * d[0], o[1] + t * d[1], o[2] + t * d[2] } };
        if (!Inside(m_Dependent, p))
        {
          continue;
        }
        const double v = ValueAt(m_Dependent, m_DepInterpolator, p);
        const Classification c = m_DepTF->Evaluate(v, m_Settings.Phong);
        const double alpha = Correct(c.Opacity, Weight(k, last, length, step));
        const double tr = (1 - a) * alpha;
        r += tr * c.Color[0];
        g += tr * c.Color[1];
        b += tr * c.Color[2];
        a += tr;
        if (a >= m_Settings.Threshold)
        {
          break;
        }
      }
      out.Dependent = { { r, g, b, a } };
    }
    return out;
  }

private:
  static double
  Weight(long k, long last, double length, double step)
  {
    if (last == 0)
    {
      return length;
    }
    if (k == 0)
    {
      return step / 2;
    }
    if (k == last)
    {
      return step / 2 + (length - last * step);
    }
    return step;
  }

  static double
  Correct(double alpha, double w)
  {
    alpha = std::clamp(alpha, 0.0, 1.0);
    return 1.0 - std::pow(1.0 - alpha, w);
  }

  static itk::ContinuousIndex<double, 3>
  Index(const VolumeType * image, const Vector3d & p)
  {
    VolumeType::PointType q;
    q[0] = p[0];
    q[1] = p[1];
    q[2] = p[2];
    itk::ContinuousIndex<double, 3> c;
    image->TransformPhysicalPointToContinuousIndex(q, c);
    return c;
  }

  static bool
  Inside(const VolumeType * image, const Vector3d & p)
  {
    const auto c = Index(image, p);
    const auto n = image->GetLargestPossibleRegion().GetSize();
    for (int a = 0; a < 3; ++a)
    {
      if (c[a] < -1e-9 || c[a] > n[a] - 1 + 1e-9)
      {
        return false;
      }
    }
    return true;
  }

  static bool
  Clip(const VolumeType * image, const Vector3d & o, const Vector3d & d, double & t0, double & t1)
  {
    const auto a = Index(image, o);
    const Vector3d od{ { o[0] + d[0], o[1] + d[1], o[2] + d[2] } };
    const auto b1 = Index(image, od);
    const auto n = image->GetLargestPossibleRegion().GetSize();
    t0 = -1e300;
    t1 = 1e300;
    for (int k = 0; k < 3; ++k)
    {
      const double b = b1[k] - a[k];
      if (std::abs(b) < 1e-12)
      {
        if (a[k] < -1e-9 || a[k] > n[k] - 1 + 1e-9)
          return false;
        continue;
      }
      double ta = (0 - a[k]) / b, tb = (n[k] - 1 - a[k]) / b;
      if (ta > tb)
        std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 <= t1;
  }

  static double
  ValueAt(const VolumeType * image, const Interpolator * interpolator, const Vector3d & p)
  {
    auto c = Index(image, p);
    const auto n = image->GetLargestPossibleRegion().GetSize();
    for (int a = 0; a < 3; ++a)
    {
      c[a] = std::clamp(c[a], 0.0, static_cast<double>(n[a] - 1));
    }
    return interpolator->EvaluateAtContinuousIndex(c);
  }

  void
  ComputeGradients()
  {
    const auto n = m_Reference->GetLargestPossibleRegion().GetSize();
    m_Gradient.assign(3 * n[0] * n[1] * n[2], 0.0);
    const auto sp = m_Reference->GetSpacing();
    const auto & D = m_Reference->GetDirection();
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
            hi[a] = std::min<long>(n[a] - 1, idx[a] + 1);
            gi[a] = (double(m_Reference->GetPixel(hi)) - double(m_Reference->GetPixel(lo))) / (hi[a] - lo[a]) / sp[a];
          }
          for (int r = 0; r < 3; ++r)
          {
            m_Gradient[3 * (x + n[0] * (y + n[1] * z)) + r] = D(r, 0) * gi[0] + D(r, 1) * gi[1] + D(r, 2) * gi[2];
          }
        }
  }

  std::array<double, 3>
  GradientAt(const Vector3d & p) const
  {
    auto c = Index(m_Reference, p);
    const auto n = m_Reference->GetLargestPossibleRegion().GetSize();
    long i0[3];
    double f[3];
    for (int a = 0; a < 3; ++a)
    {
      const double x = std::clamp(c[a], 0.0, static_cast<double>(n[a] - 1));
      i0[a] = std::min<long>(static_cast<long>(std::floor(x)), std::max<long>(0, n[a] - 2));
      f[a] = n[a] > 1 ? x - i0[a] : 0.0;
    }
    std::array<double, 3> g{ { 0, 0, 0 } };
    for (int corner = 0; corner < 8; ++corner)
    {
      double w = 1;
      long q[3];
      for (int a = 0; a < 3; ++a)
      {
        const bool up = (corner >> a) & 1;
        q[a] = std::min<long>(i0[a] + (up ? 1 : 0), n[a] - 1);
        w *= up ? f[a] : 1 - f[a];
      }
      for (int r = 0; r < 3; ++r)
        g[r] += w * m_Gradient[3 * (q[0] + n[0] * (q[1] + n[1] * q[2])) + r];
    }
    return g;
  }

  static std::array<double, 3>
  Shade(const Classification & c, const std::array<double, 3> & g, const Vector3d & d)
  {
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    std::array<double, 3> rgb;
    if (len < 1e-10)
    {
      for (int k = 0; k < 3; ++k)
        rgb[k] = std::min(1.0, c.Ambient[k] + c.Diffuse[k]);
      return rgb;
    }
    // n = -g/|g|, l = v = -d.
    const double ndotl = std::max(0.0, (g[0] * d[0] + g[1] * d[1] + g[2] * d[2]) / len);
    const double spec = ndotl > 0 ? std::pow(ndotl, c.Exponent) : 0.0;
    for (int k = 0; k < 3; ++k)
      rgb[k] = std::min(1.0, c.Ambient[k] + c.Diffuse[k] * ndotl + c.Specular[k] * spec);
    return rgb;
  }

  const VolumeType * m_Reference;
  const VolumeType * m_Dependent;
  const TransferFunction * m_RefTF;
  const TransferFunction * m_DepTF;
  CameraFrame m_Frame;
  ReferenceSettings m_Settings;
  Interpolator::Pointer m_RefInterpolator;
  Interpolator::Pointer m_DepInterpolator;
  std::vector<double> m_Gradient;
};

} // namespace testing
} // namespace depvr

#endif
