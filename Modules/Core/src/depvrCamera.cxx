#include "depvrCamera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace depvr
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

Vector3d
Cross(const Vector3d & a, const Vector3d & b)
{
  return { { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] } };
}

double
Dot(const Vector3d & a, const Vector3d & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/** Rodrigues' rotation of v about the unit axis by angle (radians, right-handed). */
Vector3d
Rotate(const Vector3d & v, const Vector3d & axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const Vector3d kxv = Cross(axis, v);
  const double kdv = Dot(axis, v);
  Vector3d r{};
  for (int i = 0; i < 3; ++i)
  {
    r[i] = v[i] * c + kxv[i] * s + axis[i] * kdv * (1.0 - c);
  }
  return r;
}

Vector3d
Normalized(const Vector3d & v)
{
  const double n = std::sqrt(Dot(v, v));
  return { { v[0] / n, v[1] / n, v[2] / n } };
}
} // namespace

std::ostream &
operator<<(std::ostream & os, CameraEnums::View view)
{
  return os << ToString(view);
}

std::string
ToString(CameraEnums::View view)
{
  switch (view)
  {
    case CameraEnums::View::Right:
      return "right";
    case CameraEnums::View::Left:
      return "left";
    case CameraEnums::View::Anterior:
      return "anterior";
    case CameraEnums::View::Posterior:
      return "posterior";
    case CameraEnums::View::Superior:
      return "superior";
    case CameraEnums::View::Inferior:
      return "inferior";
  }
  return "unknown";
}

CameraEnums::View
ViewFromString(const std::string & name)
{
  for (auto v : { CameraEnums::View::Right, CameraEnums::View::Left, CameraEnums::View::Anterior,
                  CameraEnums::View::Posterior, CameraEnums::View::Superior, CameraEnums::View::Inferior })
  {
    if (ToString(v) == name)
    {
      return v;
    }
  }
  throw std::invalid_argument("unknown view '" + name +
                              "' (expected right, left, anterior, posterior, superior or inferior)");
}

void
Camera::GetAxes(Vector3d & direction, Vector3d & up, Vector3d & right) const
{
  switch (m_View)
  {
    case CameraEnums::View::Right:
      direction = { { 1, 0, 0 } };
      up = { { 0, 0, 1 } };
      break;
    case CameraEnums::View::Left:
      direction = { { -1, 0, 0 } };
      up = { { 0, 0, 1 } };
      break;
    case CameraEnums::View::Anterior:
      direction = { { 0, 1, 0 } };
      up = { { 0, 0, 1 } };
      break;
    case CameraEnums::View::Posterior:
      direction = { { 0, -1, 0 } };
      up = { { 0, 0, 1 } };
      break;
    case CameraEnums::View::Superior:
      direction = { { 0, 0, -1 } };
      up = { { 0, -1, 0 } };
      break;
    case CameraEnums::View::Inferior:
      direction = { { 0, 0, 1 } };
      up = { { 0, -1, 0 } };
      break;
  }
  // Azimuth turns the camera position (-direction) about +z, right-handed.
  const Vector3d superior{ { 0, 0, 1 } };
  const double az = m_Azimuth * kPi / 180.0;
  direction = Rotate(direction, superior, az);
  up = Rotate(up, superior, az);
  // Elevation lifts the camera towards screen up: rotate about -right.
  right = Cross(direction, up);
  const double el = m_Elevation * kPi / 180.0;
  const Vector3d axis{ { -right[0], -right[1], -right[2] } };
  direction = Normalized(Rotate(direction, axis, el));
  up = Normalized(Rotate(up, axis, el));
  if (m_Roll != 0.0)
  {
    // Only when asked for: a camera without roll keeps the command line's axes bit for bit.
    up = Normalized(Rotate(up, direction, m_Roll * kPi / 180.0));
  }
  right = Normalized(Cross(direction, up));
}

CameraFrame
Camera::ComputeFrame(const std::vector<Vector3d> & points, unsigned int width, unsigned int height) const
{
  if (width == 0 || height == 0)
  {
    throw std::invalid_argument("picture size must be at least 1x1");
  }
  if (!(m_Zoom > 0.0) || !std::isfinite(m_Zoom))
  {
    throw std::invalid_argument("zoom must be a positive number");
  }
  CameraFrame frame;
  frame.Width = width;
  frame.Height = height;
  this->GetAxes(frame.Direction, frame.Up, frame.Right);
  if (this->HasFixedFraming())
  {
    frame.Center = m_FixedCenter;
    frame.PixelSpacing = m_FixedPixelSpacing / m_Zoom;
    return frame;
  }

  Vector3d centroid{ { 0, 0, 0 } };
  for (const Vector3d & p : points)
  {
    for (int i = 0; i < 3; ++i)
    {
      centroid[i] += p[i] / static_cast<double>(points.size());
    }
  }
  double umin = std::numeric_limits<double>::max(), umax = -umin, vmin = umin, vmax = -umin;
  for (const Vector3d & p : points)
  {
    const Vector3d d{ { p[0] - centroid[0], p[1] - centroid[1], p[2] - centroid[2] } };
    const double u = Dot(d, frame.Right);
    const double v = Dot(d, frame.Up);
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  if (points.empty())
  {
    umin = umax = vmin = vmax = 0.0;
  }
  const double uc = 0.5 * (umin + umax);
  const double vc = 0.5 * (vmin + vmax);
  // The pan's part across the view: along the rays it would only shift where they start.
  const double pu = Dot(m_Pan, frame.Right), pv = Dot(m_Pan, frame.Up);
  for (int i = 0; i < 3; ++i)
  {
    frame.Center[i] = centroid[i] + uc * frame.Right[i] + vc * frame.Up[i];
    if (pu != 0.0 || pv != 0.0)
    {
      frame.Center[i] += pu * frame.Right[i] + pv * frame.Up[i];
    }
  }
  const double fit = std::max((umax - umin) / width, (vmax - vmin) / height);
  // A single point or a line seen end-on has no extent: fall back to 1 mm per picture.
  const double base = fit > 0.0 ? fit : 1.0 / std::max(width, height);
  frame.PixelSpacing = base * (1.0 + 2.0 * kFramingMargin) / m_Zoom;
  return frame;
}

void
Camera::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "View: " << m_View << '\n'
     << indent << "Azimuth: " << m_Azimuth << '\n'
     << indent << "Roll: " << m_Roll << '\n'
     << indent << "Elevation: " << m_Elevation << '\n'
     << indent << "Zoom: " << m_Zoom << '\n'
     << indent << "Pan: " << m_Pan[0] << ' ' << m_Pan[1] << ' ' << m_Pan[2] << '\n';
}

} // namespace depvr
