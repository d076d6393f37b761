#ifndef depvrViewerWindow_h
#define depvrViewerWindow_h

#include "depvrRampEditor.h"
#include "depvrRenderWorker.h"
#include "depvrSliceView.h"
#include "depvrViewerSession.h"
#include "depvrVolumeView.h"
#include <QMainWindow>
#include <QTimer>
#include <array>
#include <memory>

class QLabel;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;

namespace depvr
{
/** \class ViewerWindow
 * \brief `depvr view`: the 3D view and the axial, coronal and sagittal fused slices in a 2x2 grid
 * (one maximised on demand), the colour bar of the dependent's window, the controls, and the
 * status line of the cursor.
 *
 * The window owns the render description the user edits (the camera, the cursor, the options) and
 * hands it to the session; the 3D frames come from the render worker: coarse ones (smaller and a
 * longer step, chosen to keep the rate) while the mouse moves, a full one on release. A coarse frame
 * never replaces the full frame of the same view. \sa ViewerSession, RenderWorker */
class ViewerWindow : public QMainWindow
{
  Q_OBJECT
public:
  /** Takes an opened session (or an empty one: the window then waits for a pair). */
  explicit ViewerWindow(std::unique_ptr<ViewerSession> session, QWidget * parent = nullptr);
  ~ViewerWindow() override;

  /** Opens a pair; on failure shows the error in a message box and returns false. */
  bool
  OpenPair(const RenderDescription & description);
  /** The description of what the window shows: the camera, the cursor, the 3D view's size. */
  RenderDescription
  Description() const;
  std::array<double, 3>
  Cursor() const
  {
    return m_Cursor;
  }
  void
  SetCursor(const std::array<double, 3> & lps);
  VolumeView *
  View3D() const
  {
    return m_View3D;
  }
  SliceView *
  Slice(SliceOrientation orientation) const
  {
    return m_Slices[static_cast<int>(orientation)];
  }
  ViewerSession &
  Session()
  {
    return *m_Session;
  }
  /** True when the 3D view shows the full frame of the current view and options. */
  bool
  IsRefined() const;
  /** The full frame shown (as RunPreparedRender made it). */
  PictureType::Pointer
  RefinedPicture() const
  {
    return m_RefinedPicture;
  }
  /** Milliseconds the last shown full frame took to render. */
  double
  RefinedMilliseconds() const
  {
    return m_RefinedMs;
  }
  /** The coarse frames' size divisor (2 = half width and height, twice the step). */
  int
  CoarseFactor() const
  {
    return m_CoarseFactor;
  }
  uint64_t
  ShownGeneration() const
  {
    return m_ShownGeneration;
  }
  uint64_t
  RequestedGeneration() const
  {
    return m_Generation;
  }
  QString
  StatusText() const;
  /** -1: the grid; 0: 3D, 1 + SliceOrientation: that slice. */
  void
  SetMaximised(int view);
  int
  Maximised() const
  {
    return m_Maximised;
  }
  /** The scene JSON that `depvr render --scene` reads (the 3D view's size as --size). Throws UserError. */
  void
  SaveScene(const std::string & path) const;
  /** The full-quality 3D picture at any size (PNG). Throws UserError. */
  void
  SaveScreenshot(const std::string & path, unsigned int width, unsigned int height);
  /** Shows an error in a message box (window modal, not blocking). */
  void
  ShowError(const QString & text);

  /** The request of a frame of what the window shows now (full: at the 3D view's size). */
  ViewerFrameRequest
  MakeRequest(bool full) const;
  /** Asks the worker for a frame of the current view. */
  void
  RequestFrame(bool full);
  /** A frame from the worker: shown unless older than the one shown, or coarse while the full
   * frame of the same view is shown. */
  void
  OnFrame(std::shared_ptr<ViewerFrame> frame);
  /** The camera of the frame shown. */
  const CameraFrame &
  ShownCameraFrame() const
  {
    return m_ShownCamera;
  }

  /** A drag whose mouse rests this long (ms) starts the full frame before the release. */
  static constexpr int kPauseRefineMs = 100;
  /** Degrees of azimuth or elevation per pixel of drag. */
  static constexpr double kDegreesPerPixel = 0.5;
  /** The pan, LPS mm (--pan; 0 before any). */
  const Vector3d &
  Pan() const
  {
    return m_Pan;
  }
  RampEditor *
  ReferenceRamp() const
  {
    return m_Ramp;
  }
  /** Removes the clip box and the clip planes. */
  void
  ClearClipping();

signals:
  void
  FrameShown(bool full);

protected:
  void
  keyPressEvent(QKeyEvent *) override;
  void
  dragEnterEvent(QDragEnterEvent *) override;
  void
  dropEvent(QDropEvent *) override;

private:
  void
  BuildInterface();
  void
  BuildControls();
  void
  RefreshSlices();
  void
  RefreshStatus();
  void
  OnSliceClicked(SliceOrientation o, long column, long row);
  void
  OnWindowDragged(QPoint delta, bool dependent);
  void
  OnClipDragged(SliceOrientation o, SliceView::LeftDrag what, const std::array<double, 3> & from,
                const std::array<double, 3> & to, bool finished);
  void
  OnRampChanged(const RampEditor::Point & lower, const RampEditor::Point & upper, bool finished);
  /** The camera parts of a checked description the window keeps apart (the pan). */
  void
  AdoptCamera(const RenderPlan & checked);
  void
  On3DClicked(QPoint pixel);
  /** Applies a change of the description; shows the error and keeps the old one if it fails. */
  bool
  ChangeOptions(const std::function<void(RenderDescription &)> & change, bool full = true);
  void
  SyncControls();
  void
  OpenDialog();
  void
  ScreenshotDialog();
  void
  SceneDialog();

  std::unique_ptr<ViewerSession> m_Session;
  std::unique_ptr<RenderWorker> m_Worker;
  RenderDescription m_D;
  std::array<double, 3> m_Cursor{ { 0, 0, 0 } };
  Vector3d m_Pan{ { 0, 0, 0 } };
  RampEditor * m_Ramp{ nullptr };
  VolumeView * m_View3D{ nullptr };
  std::array<SliceView *, 3> m_Slices{ { nullptr, nullptr, nullptr } };
  ColorBar * m_ColorBar{ nullptr };
  QLabel *m_Status{ nullptr }, *m_FrameStatus{ nullptr };
  QComboBox *m_Mode{ nullptr }, *m_Fusion{ nullptr }, *m_Display{ nullptr };
  QDoubleSpinBox *m_Threshold{ nullptr }, *m_Saturation{ nullptr }, *m_Step{ nullptr };
  QDoubleSpinBox *m_ReferenceWeight{ nullptr }, *m_SearchDepth{ nullptr }, *m_SigmoidOffset{ nullptr },
    *m_SigmoidSlope{ nullptr };
  QCheckBox * m_Shading{ nullptr };
  QTimer m_RefineTimer, m_ResizeTimer, m_PauseTimer;
  bool m_Dragging{ false };
  std::string m_FullRequestKey; // the view of the newest full frame asked for ("" once a coarse one is)
  uint64_t m_Generation{ 0 }, m_ShownGeneration{ 0 }, m_OptionsGeneration{ 0 };
  bool m_ShownFull{ false };
  std::string m_ShownKey;
  CameraFrame m_ShownCamera;
  PictureType::Pointer m_RefinedPicture;
  double m_RefinedMs{ 0.0 }, m_LastCoarseMs{ 0.0 };
  int m_CoarseFactor{ 2 };
  int m_Maximised{ -1 };
  bool m_Syncing{ false };
};
} // namespace depvr

#endif
