#ifndef depvrCamera_h
#define depvrCamera_h

#include "itkObject.h"
#include "itkObjectFactory.h"
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace depvr
{
using Vector3d = std::array<double, 3>;

/** Named views (DESIGN.md 2): the camera sits on that side of the subject. */
class CameraEnums
{
public:
  enum class View : uint8_t
  {
    Right,     // camera at -x looking +x
    Left,      // camera at +x looking -x
    Anterior,  // camera at -y looking +y
    Posterior, // camera at +y looking -y
    Superior,  // camera at +z looking -z
    Inferior   // camera at -z looking +z
  };
};
std::ostream &
operator<<(std::ostream & os, CameraEnums::View view);
/** "right", "left", ... ; throws std::invalid_argument for other names. */
CameraEnums::View
ViewFromString(const std::string & name);
std::string
ToString(CameraEnums::View view);

/** \brief The orthographic frame of one picture: what pixel (i, j) sees.
 *
 * Pixel (i, j) has column i left to right and row j top to bottom. Its ray runs along
 * Direction through Center + u * Right + v * Up with u = (i + 0.5 - W / 2) * PixelSpacing and
 * v = (H / 2 - j - 0.5) * PixelSpacing (LPS mm).
 */
struct CameraFrame
{
  Vector3d Center{ { 0, 0, 0 } };
  Vector3d Direction{ { 0, 1, 0 } };
  Vector3d Up{ { 0, 0, 1 } };
  Vector3d Right{ { 1, 0, 0 } };
  double PixelSpacing{ 1.0 };
  unsigned int Width{ 1 };
  unsigned int Height{ 1 };

  Vector3d
  RayOrigin(double column, double row) const
  {
    const double u = (column + 0.5 - 0.5 * Width) * PixelSpacing;
    const double v = (0.5 * Height - row - 0.5) * PixelSpacing;
    return { { Center[0] + u * Right[0] + v * Up[0], Center[1] + u * Right[1] + v * Up[1],
               Center[2] + u * Right[2] + v * Up[2] } };
  }
};

/** \class Camera
 * \brief Orthographic camera: a named view turned by azimuth (about the superior axis) and
 * elevation (about the screen's horizontal axis), framed on a box of world points.
 *
 * Positive azimuth moves the camera towards the picture's right, positive elevation towards
 * the picture's top (as VTK's vtkCamera::Azimuth and Elevation). Framing fits the projection of
 * the given points with a 5% margin on each side, square pixels, centred; Zoom > 1 magnifies.
 *
 * \sa CameraFrame, DependentRenderingImageFilter
 */
class Camera : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(Camera);
  using Self = Camera;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(Camera, itk::Object);

  static constexpr double kFramingMargin = 0.05; // of the fitted extent, on each side

  itkSetEnumMacro(View, CameraEnums::View);
  itkGetConstMacro(View, CameraEnums::View);
  /** Degrees. */
  itkSetMacro(Azimuth, double);
  itkGetConstMacro(Azimuth, double);
  /** Degrees. */
  itkSetMacro(Elevation, double);
  itkGetConstMacro(Elevation, double);
  /** Degrees, about the view direction after azimuth and elevation (right-handed about the
   * direction the camera looks along); default 0. The command line has no roll; the VTK bridge
   * (vtkDependentRenderingFilter) takes it from a vtkCamera's view up. */
  itkSetMacro(Roll, double);
  itkGetConstMacro(Roll, double);
  /** Must be > 0. */
  itkSetMacro(Zoom, double);
  itkGetConstMacro(Zoom, double);

  /** Fixes the frame's centre (LPS mm) and pixel spacing (mm, before zoom) instead of fitting
   * them to the points: a turntable keeps the framing of its first view. */
  void
  SetFixedFraming(const Vector3d & center, double pixelSpacing)
  {
    m_FixedCenter = center;
    m_FixedPixelSpacing = pixelSpacing;
    this->Modified();
  }
  void
  ClearFixedFraming()
  {
    m_FixedPixelSpacing = 0.0;
    this->Modified();
  }
  bool
  HasFixedFraming() const
  {
    return m_FixedPixelSpacing > 0.0;
  }

  /** View direction, screen up and screen right after view, azimuth and elevation. */
  void
  GetAxes(Vector3d & direction, Vector3d & up, Vector3d & right) const;

  /** Frames the camera on the projection of points (e.g. the 8 corners of a domain). */
  CameraFrame
  ComputeFrame(const std::vector<Vector3d> & points, unsigned int width, unsigned int height) const;

protected:
  Camera() = default;
  ~Camera() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  CameraEnums::View m_View{ CameraEnums::View::Anterior };
  double m_Azimuth{ 0.0 };
  double m_Elevation{ 0.0 };
  double m_Roll{ 0.0 };
  double m_Zoom{ 1.0 };
  Vector3d m_FixedCenter{ { 0, 0, 0 } };
  double m_FixedPixelSpacing{ 0.0 };
};

} // namespace depvr

#endif
