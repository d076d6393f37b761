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
/** A point or direction in LPS (mm for points). */
using Vector3d = std::array<double, 3>;

/** \class CameraEnums
 * \brief Named views (DESIGN.md 2): the camera sits on that side of the subject.
 * \ingroup depvrCore */
class CameraEnums
{
public:
  /** The six named views, along the LPS axes. */
  enum class View : uint8_t
  {
    /** Camera at -x (the subject's right) looking +x. */
    Right,     // camera at -x looking +x
    /** Camera at +x (the subject's left) looking -x. */
    Left,      // camera at +x looking -x
    /** Camera at -y (the front) looking +y. */
    Anterior,  // camera at -y looking +y
    /** Camera at +y (the back) looking -y. */
    Posterior, // camera at +y looking -y
    /** Camera at +z (above) looking -z. */
    Superior,  // camera at +z looking -z
    /** Camera at -z (below) looking +z. */
    Inferior   // camera at -z looking +z
  };
};
/** \brief Writes the view's name ("right", "left", ...).
 * \ingroup depvrCore */
std::ostream &
operator<<(std::ostream & os, CameraEnums::View view);
/** \brief "right", "left", ... ; throws std::invalid_argument for other names.
 * \ingroup depvrCore */
CameraEnums::View
ViewFromString(const std::string & name);
/** \brief The view's name ("right", "left", ...), as ViewFromString reads it.
 * \ingroup depvrCore */
std::string
ToString(CameraEnums::View view);

/** \brief The orthographic frame of one picture: what pixel (i, j) sees.
 *
 * Pixel (i, j) has column i left to right and row j top to bottom. Its ray runs along
 * Direction through Center + u * Right + v * Up with u = (i + 0.5 - W / 2) * PixelSpacing and
 * v = (H / 2 - j - 0.5) * PixelSpacing (LPS mm).
 * \ingroup depvrCore
 * \sa Camera
 */
struct CameraFrame
{
  /** The picture's centre, LPS in mm (default the origin). */
  Vector3d Center{ { 0, 0, 0 } };
  /** The unit direction the rays run along (default +y, anterior view). */
  Vector3d Direction{ { 0, 1, 0 } };
  /** The unit screen up, LPS (default +z). */
  Vector3d Up{ { 0, 0, 1 } };
  /** The unit screen right, LPS (default +x). */
  Vector3d Right{ { 1, 0, 0 } };
  /** Size of a pixel in mm (default 1). */
  double PixelSpacing{ 1.0 };
  /** Picture width in pixels (default 1). */
  unsigned int Width{ 1 };
  /** Picture height in pixels (default 1). */
  unsigned int Height{ 1 };

  /** Where the ray of pixel (column, row) crosses the plane through Center, LPS in mm; fractional pixels allowed. */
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
 * \code
 * auto camera = depvr::Camera::New();
 * camera->SetView(depvr::CameraEnums::View::Right);
 * camera->SetAzimuth(30.0); // degrees
 * const depvr::CameraFrame frame = camera->ComputeFrame(corners, 512, 512);
 * \endcode
 * \ingroup depvrCore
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

  /** The margin framing leaves on each side, as a fraction of the fitted extent (0.05). */
  static constexpr double kFramingMargin = 0.05; // of the fitted extent, on each side

  /** The named view the camera starts from (default Anterior). */
  itkSetEnumMacro(View, CameraEnums::View);
  /** The named view. */
  itkGetConstMacro(View, CameraEnums::View);
  /** Azimuth in degrees, about the superior axis; positive towards the picture's right (default 0). */
  itkSetMacro(Azimuth, double);
  /** Azimuth in degrees. */
  itkGetConstMacro(Azimuth, double);
  /** Elevation in degrees, about the screen's horizontal axis; positive towards the picture's top (default 0). */
  itkSetMacro(Elevation, double);
  /** Elevation in degrees. */
  itkGetConstMacro(Elevation, double);
  /** Degrees, about the view direction after azimuth and elevation (right-handed about the
   * direction the camera looks along); default 0. The command line has no roll; the VTK bridge
   * (vtkDependentRenderingFilter) takes it from a vtkCamera's view up. */
  itkSetMacro(Roll, double);
  /** Roll in degrees. */
  itkGetConstMacro(Roll, double);
  /** Magnification of the fitted framing, > 1 magnifies; must be > 0 (default 1). */
  itkSetMacro(Zoom, double);
  /** Magnification of the fitted framing. */
  itkGetConstMacro(Zoom, double);
  /** Moves the fitted frame's centre (the focal point, as vtkCamera's pan moves it) by this
   * vector, LPS mm; only its part across the view direction counts, so the sample grid along the
   * rays stays where it was (default 0; a fixed framing ignores it). */
  void
  SetPan(const Vector3d & pan)
  {
    if (pan != m_Pan)
    {
      m_Pan = pan;
      this->Modified();
    }
  }
  /** The pan, LPS mm. */
  const Vector3d &
  GetPan() const
  {
    return m_Pan;
  }

  /** Fixes the frame's centre (LPS mm) and pixel spacing (mm, before zoom) instead of fitting
   * them to the points: a turntable keeps the framing of its first view. */
  void
  SetFixedFraming(const Vector3d & center, double pixelSpacing)
  {
    m_FixedCenter = center;
    m_FixedPixelSpacing = pixelSpacing;
    this->Modified();
  }
  /** Goes back to fitting the frame to the points (undoes SetFixedFraming). */
  void
  ClearFixedFraming()
  {
    m_FixedPixelSpacing = 0.0;
    this->Modified();
  }
  /** Whether SetFixedFraming is in force. */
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
  Vector3d m_Pan{ { 0, 0, 0 } };
  Vector3d m_FixedCenter{ { 0, 0, 0 } };
  double m_FixedPixelSpacing{ 0.0 };
};

} // namespace depvr

#endif
