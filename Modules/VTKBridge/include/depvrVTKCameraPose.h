#ifndef depvrVTKCameraPose_h
#define depvrVTKCameraPose_h

#include "depvrCamera.h"

class vtkCamera;

namespace depvr
{
/** \class VTKCameraPose
 * \brief A vtkCamera in depvr's terms: the anterior view turned by azimuth, elevation and roll
 * (degrees, Camera's conventions, which are vtkCamera::Azimuth's and Elevation's), the frame's
 * centre (the focal point, LPS mm) and its pixel spacing (mm).
 *
 * VTK world coordinates are taken as LPS millimetres (see VolumeToVTK). The angles are rounded to
 * kAngleQuantumDegrees so that a camera turned by whole or decimal angles (vtkCamera::Azimuth(30),
 * Elevation(20)) gives back exactly the angles the command line parses from "--azimuth 30
 * --elevation 20", and so the same picture bit for bit; a roll below the quantum is no roll.
 * \ingroup depvrVTKBridge
 * \sa PoseFromVTKCamera, ApplyPose, vtkDependentRenderingFilter */
struct VTKCameraPose
{
  /** The angles' rounding step, degrees. */
  static constexpr double kAngleQuantumDegrees = 1e-9;
  /** Degrees about the superior axis, from the anterior view (Camera::SetAzimuth). */
  double Azimuth = 0.0;
  /** Degrees towards the screen's top (Camera::SetElevation). */
  double Elevation = 0.0;
  /** Degrees about the view direction (Camera::SetRoll). */
  double Roll = 0.0;
  /** The picture's centre: the camera's focal point, LPS mm. */
  Vector3d Center{ { 0, 0, 0 } };
  /** Millimetres per pixel, square pixels. */
  double PixelSpacing = 1.0;
};

/** \brief The pose of a camera for a picture of the given height in pixels.
 *
 * The direction is the camera's direction of projection; the screen's up is its view up made
 * orthogonal to that direction; the pixel spacing is 2 x ParallelScale / height with parallel
 * projection, or the height seen at the focal point (2 x distance x tan(ViewAngle / 2)) / height
 * with perspective (depvr renders orthographically). Throws std::invalid_argument for a camera
 * whose view up is parallel to its direction or a height of 0.
 * \ingroup depvrVTKBridge */
VTKCameraPose
PoseFromVTKCamera(vtkCamera * camera, unsigned int height);

/** \brief Sets camera to the pose: anterior view, the pose's angles, zoom 1 and the pose's centre
 * and pixel spacing as fixed framing.
 * \ingroup depvrVTKBridge */
void
ApplyPose(const VTKCameraPose & pose, Camera * camera);

} // namespace depvr

#endif
