#include "depvrVTKCameraPose.h"

#include "vtkCamera.h"
#include <cmath>
#include <stdexcept>

namespace depvr
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

double
Quantized(double degrees)
{
  // Divided by the (exact) number of quanta per degree, not multiplied by the (inexact) quantum:
  // round(30e9) / 1e9 is 30 exactly, the double "30" parses to, and so for any decimal angle.
  const double perDegree = std::round(1.0 / VTKCameraPose::kAngleQuantumDegrees);
  const double q = std::round(degrees * perDegree) / perDegree;
  // round() of a value below half a quantum is +-0: no roll is exactly 0.
  return q == 0.0 ? 0.0 : q;
}

double
Dot(const Vector3d & a, const Vector3d & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

VTKCameraPose
PoseFromVTKCamera(vtkCamera * camera, unsigned int height)
{
  if (!camera)
  {
    throw std::invalid_argument("no camera");
  }
  if (height == 0)
  {
    throw std::invalid_argument("picture height must be at least 1");
  }
  Vector3d d;
  camera->GetDirectionOfProjection(d.data());
  Vector3d up;
  camera->GetViewUp(up.data());
  // The view up made orthogonal to the direction (vtkCamera::Elevation leaves it as it was).
  const double along = Dot(up, d);
  for (int i = 0; i < 3; ++i)
  {
    up[i] -= along * d[i];
  }
  const double n = std::sqrt(Dot(up, up));
  if (!(n > 1e-12))
  {
    throw std::invalid_argument("the camera's view up is parallel to its direction of projection");
  }
  for (double & c : up)
  {
    c /= n;
  }

  // Anterior view turned by azimuth a and elevation e looks along (-sin a cos e, cos a cos e, -sin e).
  VTKCameraPose pose;
  const double horizontal = std::hypot(d[0], d[1]);
  pose.Elevation = Quantized(std::atan2(-d[2], horizontal) * 180.0 / kPi);
  pose.Azimuth = horizontal > 1e-12 ? Quantized(std::atan2(-d[0], d[1]) * 180.0 / kPi) : 0.0;

  // Roll: the angle from the unrolled screen up to the camera's, right-handed about the direction.
  auto unrolled = Camera::New();
  unrolled->SetAzimuth(pose.Azimuth);
  unrolled->SetElevation(pose.Elevation);
  Vector3d d0, up0, right0;
  unrolled->GetAxes(d0, up0, right0);
  const Vector3d c{ { up0[1] * up[2] - up0[2] * up[1], up0[2] * up[0] - up0[0] * up[2],
                      up0[0] * up[1] - up0[1] * up[0] } };
  pose.Roll = Quantized(std::atan2(Dot(c, d0), Dot(up0, up)) * 180.0 / kPi);

  camera->GetFocalPoint(pose.Center.data());
  double halfHeight = camera->GetParallelScale();
  if (!camera->GetParallelProjection())
  {
    halfHeight = camera->GetDistance() * std::tan(0.5 * camera->GetViewAngle() * kPi / 180.0);
  }
  if (!(halfHeight > 0.0) || !std::isfinite(halfHeight))
  {
    throw std::invalid_argument("the camera sees no extent (parallel scale or view angle)");
  }
  // Half the height over half the rows: exact for a power-of-two height.
  pose.PixelSpacing = halfHeight / (0.5 * height);
  return pose;
}

void
ApplyPose(const VTKCameraPose & pose, Camera * camera)
{
  camera->SetView(CameraEnums::View::Anterior);
  camera->SetAzimuth(pose.Azimuth);
  camera->SetElevation(pose.Elevation);
  camera->SetRoll(pose.Roll);
  camera->SetZoom(1.0);
  camera->SetFixedFraming(pose.Center, pose.PixelSpacing);
}

} // namespace depvr
