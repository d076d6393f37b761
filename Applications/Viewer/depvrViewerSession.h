#ifndef depvrViewerSession_h
#define depvrViewerSession_h

// The viewer's state without Qt: the pair in memory, the render description the user edits, the
// prepared renderer (Modules/Scene's PrepareRender), the 2D slices (the code of `depvr slices`),
// and what lies under the cursor. The window drives it from the GUI thread; the render worker calls
// RenderFrame from its own thread (one mutex guards the prepared renderer).

#include "depvrOrthoSlice.h"
#include "depvrRenderScene.h"
#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace depvr
{
/** One frame of the 3D view: the camera and the picture size and step it is rendered with. A full
 * frame uses the description's own step at the view's size; a coarse one (while the mouse drags)
 * a smaller picture and a longer step. */
struct ViewerFrameRequest
{
  double Azimuth{ 0.0 }, Elevation{ 0.0 }, Zoom{ 1.0 };
  Vector3d Pan{ { 0, 0, 0 } };          // LPS mm, as --pan
  unsigned int Width{ 1 }, Height{ 1 }; // the picture rendered
  double Step{ 0.5 };                   // mm
  bool Full{ true };
  uint64_t Generation{ 0 }; // increases with every request the window makes
  std::string ViewKey;      // what the frame shows (camera, view size, options), whatever its quality
};

/** A rendered frame, as `RunPreparedRender` makes it (the cursor drawn as `--cursor`). */
struct ViewerFrame
{
  ViewerFrameRequest Request;
  PictureType::Pointer Picture; // null when the render failed: Error says why
  CameraFrame Frame;
  std::string Error;
  double Milliseconds{ 0.0 };
};

/** What lies under the cursor: the status line. */
struct CursorReport
{
  std::array<double, 3> LPS{ { 0, 0, 0 } }, RAS{ { 0, 0, 0 } };
  std::array<long, 3> ReferenceIndex{ { 0, 0, 0 } }, DependentIndex{ { 0, 0, 0 } };
  bool InsideReference{ false }, InsideDependent{ false };
  double ReferenceValue{ 0.0 }, DependentValue{ 0.0 }; // trilinear, NaN outside the domain
};

/** \class ViewerSession
 * \brief The pair, its render description and its prepared renderer, for `depvr view`.
 *
 * Open reads the volumes of a description (with the command line's checks and messages); Apply
 * changes its options (re-preparing only what they touch: the transfer functions are rebuilt only
 * when theirs change, a cursor alone changes no renderer). RenderFrame runs the prepared renderer
 * with a camera, size and step: a full frame is what `depvr render` of Description() with that
 * camera, size and step gives, bit for bit, because it runs the same PrepareRender and
 * RunPreparedRender. \sa RenderDescription, PrepareRender, RunPreparedRender, SlicePanel */
class ViewerSession
{
public:
  /** Validates, reads and prepares; throws UserError (the session is unchanged then). */
  void
  Open(const RenderDescription & description);
  /** Changes the options (the volumes stay); throws UserError (the session is unchanged then). */
  void
  Apply(const RenderDescription & description);
  bool
  IsOpen() const
  {
    return static_cast<bool>(m_Reference);
  }
  /** The description as last opened or applied. */
  RenderDescription
  Description() const;

  /** The transfer functions in use, as the sidecar describes them. */
  nlohmann::json
  TransferFunctionJson() const;

  /** Renders one frame (thread-safe). */
  ViewerFrame
  RenderFrame(const ViewerFrameRequest & request);

  /** What the ray of pixel (u, v) of a full frame of this camera meets (`depvr pick`). */
  DependentRenderingImageFilter::PickResult
  Pick(const ViewerFrameRequest & request, unsigned int u, unsigned int v);

  /** The camera frame a request's picture has, without rendering it (Camera::ComputeFrame on the
   * reference domain, as the renderer frames it). */
  CameraFrame
  FrameOf(const ViewerFrameRequest & request) const;

  /** The reference's smallest and largest value (the transfer-function editor's range). */
  std::array<double, 2>
  ReferenceRange() const
  {
    return m_ReferenceRange;
  }

  /** The slice through the cursor as `depvr slices` colours it (the volumes as read, windowed by
   * the slice windows), without annotations; `geometry` receives its pixel grid. */
  PictureType::Pointer
  Slice(SliceOrientation orientation, const std::array<double, 3> & cursor, bool radiological,
        SliceGeometry & geometry);
  /** The slice windows (LOW, HIGH in the volumes' units; default P1,P99 of the non-zero voxels, as
   * `depvr slices`). */
  std::array<double, 2>
  ReferenceWindow() const
  {
    return m_ReferenceWindow;
  }
  std::array<double, 2>
  DependentWindow() const
  {
    return m_DependentWindow;
  }
  void
  SetSliceWindows(const std::array<double, 2> & reference, const std::array<double, 2> & dependent);
  FusionColorMapEnums::ColorMap
  SliceColorMap() const;

  CursorReport
  ReportAt(const std::array<double, 3> & lps) const;
  /** The centre of the reference domain. */
  std::array<double, 3>
  DomainCentre() const;
  const VolumeType *
  Reference() const
  {
    return m_Reference;
  }
  const VolumeType *
  Dependent() const
  {
    return m_Dependent;
  }

private:
  void
  Prepare(const RenderDescription & d, RenderPlan & plan, const RenderPlan * previous) const;

  mutable std::mutex m_Mutex; // the prepared renderer and the description
  RenderDescription m_Description;
  RenderPlan m_Plan;
  VolumeType::Pointer m_Reference, m_Dependent; // as read
  AffineTransformType::ConstPointer m_Transform;
  // The slices' volumes, windowed onto [0,1].
  VolumeType::Pointer m_SliceReference, m_SliceDependent;
  std::array<double, 2> m_ReferenceWindow{ { 0, 1 } }, m_DependentWindow{ { 0, 1 } };
  std::array<double, 2> m_ReferenceRange{ { 0, 1 } };
};

/** The keys of a scene that only the camera and the picture's size and step set: a change of
 * these alone re-renders with the same prepared renderer. */
bool
IsCameraKey(const std::string & key);

} // namespace depvr

#endif
