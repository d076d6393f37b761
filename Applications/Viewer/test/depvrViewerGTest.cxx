// depvr view under a display server (Xvfb, Mesa-free: the viewer paints depvr's own pictures):
// scripted mouse and key events (QTest) on the window, checked against the geometry of a
// synthetic pair, the camera's formulas, `depvr render --scene` and the command line's contract.
#include "depvrCommands.h"
#include "depvrRenderWorker.h"
#include "depvrViewerWindow.h"
#include "depvrVolumeIO.h"
#include "itkImageFileReader.h"
#include <QApplication>
#include <QElapsedTimer>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QMessageBox>
#include <QStatusBar>
#include <QTest>
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>

namespace depvr
{
namespace
{
// The reference: a ball of radius kRadius mm (value 100 inside, 0 outside) centred at the origin,
// on a grid of kSize voxels of kSpacing mm from kOrigin; the dependent: 10 within 6 mm of the
// centre, 2 elsewhere in the ball, on the same grid.
constexpr unsigned int kSize[3] = { 41, 33, 25 };
constexpr double kSpacing[3] = { 1.0, 1.5, 2.0 };
constexpr double kOrigin[3] = { -20.0, -24.0, -24.0 };
constexpr double kRadius = 12.0;

std::string
Dir()
{
  const std::string dir = std::string(DEPVR_VIEWER_TEST_DIR) + "/viewer-test-" + std::to_string(::getpid());
  ::mkdir(dir.c_str(), 0755);
  return dir;
}

struct Pair
{
  std::string Reference, Dependent;
};

const Pair &
TestPair()
{
  static Pair pair = [] {
    Pair p;
    p.Reference = Dir() + "/reference.nrrd";
    p.Dependent = Dir() + "/dependent.nrrd";
    for (int which = 0; which < 2; ++which)
    {
      auto image = VolumeType::New();
      VolumeType::RegionType region;
      region.SetSize({ { kSize[0], kSize[1], kSize[2] } });
      image->SetRegions(region);
      VolumeType::SpacingType spacing;
      VolumeType::PointType origin;
      for (int a = 0; a < 3; ++a)
      {
        spacing[a] = kSpacing[a];
        origin[a] = kOrigin[a];
      }
      image->SetSpacing(spacing);
      image->SetOrigin(origin);
      image->Allocate();
      for (unsigned k = 0; k < kSize[2]; ++k)
        for (unsigned j = 0; j < kSize[1]; ++j)
          for (unsigned i = 0; i < kSize[0]; ++i)
          {
            const double x = kOrigin[0] + i * kSpacing[0], y = kOrigin[1] + j * kSpacing[1], z = kOrigin[2] + k * kSpacing[2];
            const double r = std::sqrt(x * x + y * y + z * z);
            const float v = which == 0 ? (r <= kRadius ? 100.f : 0.f) : (r <= 6.0 ? 10.f : (r <= kRadius ? 2.f : 0.f));
            image->SetPixel({ { i, j, k } }, v);
          }
      AtomicOutputs files;
      files.Write(image.GetPointer(), which == 0 ? p.Reference : p.Dependent);
      files.Commit();
    }
    return p;
  }();
  return pair;
}

RenderDescription
TestDescription()
{
  RenderDescription d;
  d.Reference = TestPair().Reference;
  d.Dependent = TestPair().Dependent;
  // Opaque from 55 on: the reference terminates at the first sample past the ball's interpolated
  // surface (its value crosses 55 between the last outside and the first inside voxel).
  d.RefOpacity = "0:0,54:0,55:1";
  d.Threads = 2;
  return d;
}

template <typename P>
bool
WaitFor(P pred, int ms = 20000)
{
  QElapsedTimer t;
  t.start();
  while (!pred())
  {
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (t.elapsed() > ms)
      return false;
  }
  return true;
}

/** A shown window on the test pair, its 3D view at a fixed size, refined. */
std::unique_ptr<ViewerWindow>
OpenWindow(const RenderDescription & d = TestDescription())
{
  auto w = std::make_unique<ViewerWindow>(std::make_unique<ViewerSession>());
  w->View3D()->setFixedSize(240, 200);
  w->resize(900, 800);
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  EXPECT_TRUE(w->OpenPair(d));
  EXPECT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  return w;
}

/** The widget point at the centre of slice pixel (column, row). */
QPoint
WidgetPoint(const SliceView * s, long column, long row)
{
  const QPointF o = s->Origin();
  const double scale = s->Scale();
  return QPoint(static_cast<int>(std::floor(o.x() + scale * (column + 0.5))),
                static_cast<int>(std::floor(o.y() + scale * (row + 0.5))));
}

/** A mouse move with a button held (QTest::mouseMove carries no buttons in Qt 5). */
void
DragTo(QWidget * w, QPoint p, Qt::MouseButton button = Qt::LeftButton, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
  QMouseEvent e(QEvent::MouseMove, p, w->mapToGlobal(p), Qt::NoButton, button, modifiers);
  QApplication::sendEvent(w, &e);
}

/** A drag from a to b in steps, with a button and modifiers held. */
void
Drag(QWidget * w, QPoint a, QPoint b, Qt::MouseButton button, Qt::KeyboardModifiers modifiers, int steps = 5)
{
  QTest::mousePress(w, button, modifiers, a);
  for (int i = 1; i <= steps; ++i)
    DragTo(w, a + (b - a) * i / steps, button, modifiers);
  QTest::mouseRelease(w, button, modifiers, b);
}

int
RunCapturing(const std::string & command, std::string & output)
{
  output.clear();
  FILE * p = ::popen((command + " 2>&1").c_str(), "r");
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), p)) > 0)
    output.append(buffer, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<QString> gMessages;
void
CaptureMessages(QtMsgType type, const QMessageLogContext &, const QString & text)
{
  if (type != QtDebugMsg && type != QtInfoMsg)
    gMessages.push_back(text);
}
} // namespace

TEST(Viewer, SliceClickPutsTheCursorOnTheVoxelUnderTheMouse)
{
  auto w = OpenWindow();
  // The axial slice, radiological: the patient's right (-x) on the screen's left, anterior (-y) at
  // the top; slice pixels of the finest spacing (1 mm). Ten pixels right and six down of the cursor
  // pixel is 10 mm along +x and 6 mm along +y: from the centre (0, 0, 0), voxel (20 + 10, 16 + 4, 12).
  SliceView * axial = w->Slice(SliceOrientation::Axial);
  const SliceGeometry g = axial->Geometry();
  ASSERT_DOUBLE_EQ(g.Spacing, 1.0);
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, WidgetPoint(axial, g.CursorColumn + 10, g.CursorRow + 6));
  EXPECT_NEAR(w->Cursor()[0], 10.0, 1e-9);
  EXPECT_NEAR(w->Cursor()[1], 6.0, 1e-9);
  EXPECT_NEAR(w->Cursor()[2], 0.0, 1e-9);
  const CursorReport r = w->Session().ReportAt(w->Cursor());
  EXPECT_EQ(r.ReferenceIndex, (std::array<long, 3>{ { 30, 20, 12 } }));
  EXPECT_DOUBLE_EQ(r.ReferenceValue, 100.0); // inside the ball (|p| = 11.7 mm)
  EXPECT_TRUE(w->StatusText().contains("LPS 10.00 6.00 0.00  RAS"));
  EXPECT_TRUE(w->StatusText().contains("RAS -10.00 -6.00 0.00 mm"));
  EXPECT_TRUE(w->StatusText().contains("reference [30 20 12] 100"));
  // The other slices pass through the new cursor; the 3D view draws it (as --cursor).
  EXPECT_DOUBLE_EQ(w->Slice(SliceOrientation::Coronal)->Geometry().Cursor[1], 6.0);
  EXPECT_DOUBLE_EQ(w->Slice(SliceOrientation::Sagittal)->Geometry().Cursor[0], 10.0);
  EXPECT_EQ(w->Description().Cursor, "10,6,0");
  // Sagittal: anterior on the left, superior at the top. Four pixels left and five up: y - 4 mm,
  // z + 5 mm from (10, 6, 0): voxel index y (2 - (-24)) / 1.5 = 17.33 -> 17, z 5 / 2 + 12 = 14.5 -> 15 (rounded).
  SliceView * sagittal = w->Slice(SliceOrientation::Sagittal);
  const SliceGeometry s = sagittal->Geometry();
  QTest::mouseClick(sagittal, Qt::LeftButton, Qt::NoModifier, WidgetPoint(sagittal, s.CursorColumn - 4, s.CursorRow - 5));
  EXPECT_NEAR(w->Cursor()[0], 10.0, 1e-9);
  EXPECT_NEAR(w->Cursor()[1], 2.0, 1e-9);
  EXPECT_NEAR(w->Cursor()[2], 5.0, 1e-9);
  // Neurological display mirrors the axial slice: a click right of the cursor goes to -x.
  w->SetCursor({ { 0, 0, 0 } });
  RenderDescription d = w->Description();
  ASSERT_TRUE(w->OpenPair([&] { d.Display = "neurological"; return d; }()));
  const SliceGeometry n = axial->Geometry();
  QTest::mouseClick(axial, Qt::LeftButton, Qt::NoModifier, WidgetPoint(axial, n.CursorColumn + 3, n.CursorRow));
  EXPECT_NEAR(w->Cursor()[0], -3.0, 1e-9);
}

TEST(Viewer, ClickIn3DPutsTheCursorOnTheSurfaceUnderThePixel)
{
  auto w = OpenWindow();
  // Anterior view (the camera at -y looking +y): the centre pixel's ray, within a pixel of x = z = 0,
  // meets the ball at its front: the reference is 0 up to the last voxel row outside the ball
  // (y = -13.5 mm) and opaque on the first row inside (y = -12 mm, 100 at the voxel centre, above
  // 55 a pixel away); the first opaque sample is within one step (0.5 mm) past the crossing.
  VolumeView * view = w->View3D();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, QPoint(120, 100));
  const auto c = w->Cursor();
  const double pixel = w->ShownCameraFrame().PixelSpacing;
  EXPECT_NEAR(c[0], 0.0, pixel);
  EXPECT_NEAR(c[2], 0.0, pixel);
  EXPECT_GT(c[1], -13.5);
  EXPECT_LE(c[1], -12.0 + 0.5);
  // The slices went there.
  EXPECT_DOUBLE_EQ(w->Slice(SliceOrientation::Axial)->Geometry().Cursor[2], c[2]);
  EXPECT_DOUBLE_EQ(w->Slice(SliceOrientation::Coronal)->Geometry().Cursor[1], c[1]);
  // A pixel whose ray misses the ball leaves the cursor where it is.
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, QPoint(2, 2));
  EXPECT_EQ(w->Cursor(), c);
}

TEST(Viewer, DragRotatesTheCameraHalfADegreePerPixel)
{
  auto w = OpenWindow();
  VolumeView * view = w->View3D();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, QPoint(60, 50));
  for (int i = 1; i <= 6; ++i)
    DragTo(view, QPoint(60 + 10 * i, 50 + 4 * i));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, QPoint(120, 74));
  // 60 pixels right: azimuth -30 deg (the camera moves to the picture's left); 24 down: elevation +12.
  EXPECT_DOUBLE_EQ(w->Description().Azimuth, -30.0);
  EXPECT_DOUBLE_EQ(w->Description().Elevation, 12.0);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  // The anterior view's direction (0, 1, 0) turned by -30 deg about superior, then tilted 12 deg
  // up: the camera rises, so it looks down (-z).
  const double a = -30.0 * M_PI / 180.0, e = 12.0 * M_PI / 180.0;
  const Vector3d expected{ { -std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), -std::sin(e) } };
  const CameraFrame & f = w->ShownCameraFrame();
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(f.Direction[k], expected[k], 1e-9) << k;
  EXPECT_EQ(w->RefinedPicture()->GetBufferedRegion().GetSize(0), 240u);
  EXPECT_EQ(w->RefinedPicture()->GetBufferedRegion().GetSize(1), 200u);
}

TEST(Viewer, PanDragMovesThePictureWithTheMouse)
{
  auto w = OpenWindow();
  VolumeView * view = w->View3D();
  const CameraFrame before = w->ShownCameraFrame();
  // Shift + left drag (or the middle button) by (+30, +20) pixels: the focal point moves by 30
  // pixels to the picture's left and 20 up, in the view plane, so the picture follows the mouse.
  Drag(view, QPoint(60, 50), QPoint(90, 70), Qt::LeftButton, Qt::ShiftModifier);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  const CameraFrame & after = w->ShownCameraFrame();
  const double s = before.PixelSpacing;
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(after.Center[k] - before.Center[k], s * (-30.0 * before.Right[k] + 20.0 * before.Up[k]), 1e-9) << k;
    EXPECT_DOUBLE_EQ(after.Direction[k], before.Direction[k]) << k;
  }
  EXPECT_EQ(after.PixelSpacing, before.PixelSpacing);
  EXPECT_EQ(w->Description().Azimuth, 0.0); // a pan does not rotate
  // The ball's centre, at the view's centre pixel before, is now 30 right and 20 down of it: a
  // click there picks the ball's front (x = z = 0 within a pixel, y at the surface, -12 mm).
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, QPoint(150, 120));
  const auto c = w->Cursor();
  EXPECT_NEAR(c[0], 0.0, s);
  EXPECT_NEAR(c[2], 0.0, s);
  EXPECT_GT(c[1], -13.5);
  EXPECT_LE(c[1], -12.0 + 0.5);
  // The middle button pans the same way; a named view starts afresh (no pan).
  Drag(view, QPoint(60, 50), QPoint(50, 50), Qt::MiddleButton, Qt::NoModifier);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(w->ShownCameraFrame().Center[k] - before.Center[k], s * (-20.0 * before.Right[k] + 20.0 * before.Up[k]), 1e-9) << k;
  QTest::keyClick(w.get(), Qt::Key_A);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  EXPECT_EQ(w->Description().Pan, "");
  for (int k = 0; k < 3; ++k)
    EXPECT_DOUBLE_EQ(w->ShownCameraFrame().Center[k], before.Center[k]) << k;
}

TEST(Viewer, ClipDragsInTheSlicesSetTheClipBoxToTheMillimetresUnderTheMouse)
{
  auto w = OpenWindow();
  // The axial slice (radiological: +x to the right, +y down, 1 mm pixels) through the centre:
  // Shift + drag from 5 pixels left and 4 up of the cursor to 8 right and 6 down.
  SliceView * axial = w->Slice(SliceOrientation::Axial);
  const SliceGeometry g = axial->Geometry();
  Drag(axial, WidgetPoint(axial, g.CursorColumn - 5, g.CursorRow - 4), WidgetPoint(axial, g.CursorColumn + 8, g.CursorRow + 6),
       Qt::LeftButton, Qt::ShiftModifier);
  // x and y from the drag; z the reference domain's (-24 to 24 mm); the cursor stays.
  EXPECT_EQ(w->Description().ClipBox, "-5,8,-4,6,-24,24");
  EXPECT_EQ(w->Cursor(), (std::array<double, 3>{ { 0, 0, 0 } }));
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  // Seen from the front, the ball now starts at the box's face y = -4 (inside the ball, opaque):
  // the centre pixel's ray terminates within a step behind it.
  QTest::mouseClick(w->View3D(), Qt::LeftButton, Qt::NoModifier, QPoint(120, 100));
  EXPECT_GT(w->Cursor()[1], -4.0 - 1e-5) << std::setprecision(17) << w->Cursor()[1]; // a float termination map
  EXPECT_LE(w->Cursor()[1], -4.0 + 0.5);
  // Ctrl + drag in the coronal slice (+x to the right), 6 pixels to the left of the cursor: the
  // plane x > (cursor x - 6) keeps the side the drag came from.
  w->SetCursor({ { 0, 0, 0 } });
  SliceView * coronal = w->Slice(SliceOrientation::Coronal);
  const SliceGeometry gc = coronal->Geometry();
  Drag(coronal, WidgetPoint(coronal, gc.CursorColumn, gc.CursorRow), WidgetPoint(coronal, gc.CursorColumn - 6, gc.CursorRow + 1),
       Qt::LeftButton, Qt::ControlModifier);
  EXPECT_EQ(w->Description().ClipPlanes, (std::vector<std::string>{ "x>-6" }));
  EXPECT_EQ(w->Description().ClipBox, "-5,8,-4,6,-24,24");
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  // C clears both.
  QTest::keyClick(w.get(), Qt::Key_C);
  EXPECT_EQ(w->Description().ClipBox, "");
  EXPECT_TRUE(w->Description().ClipPlanes.empty());
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
}

TEST(Viewer, RampEditorDragSetsTheReferenceOpacityAndTheScene)
{
  RenderDescription d = TestDescription();
  d.RefOpacity.clear(); // the default ramp from the data
  auto w = OpenWindow(d);
  RampEditor * ramp = w->ReferenceRamp();
  ASSERT_TRUE(ramp->isEnabled());
  // The default ramp of the 0/100 ball (docs/conventions.md: 0 to the non-zero voxels' value,
  // opacity 0.6 per mm at the top).
  EXPECT_DOUBLE_EQ(ramp->Lower().Value, 0.0);
  EXPECT_DOUBLE_EQ(ramp->Upper().Value, 100.0);
  EXPECT_DOUBLE_EQ(ramp->Upper().Opacity, kRefOpacityDefault);
  const QImage before = w->View3D()->Image();
  // Drag the upper point to 60% across (value 60 of 0..100) and a quarter up (opacity 0.25).
  const QRectF r = ramp->PlotRect();
  const QPointF target(r.left() + 0.6 * r.width(), r.bottom() - 0.25 * r.height());
  const QPoint start = ramp->ToWidget(ramp->Upper()).toPoint();
  Drag(ramp, start, target.toPoint(), Qt::LeftButton, Qt::NoModifier);
  const RampEditor::Point upper = ramp->Upper();
  EXPECT_NEAR(upper.Value, 60.0, 100.0 / r.width()); // within the pixel the mouse is on
  EXPECT_NEAR(upper.Opacity, 0.25, 1.0 / r.height());
  EXPECT_DOUBLE_EQ(ramp->Lower().Value, 0.0);
  char text[100];
  std::snprintf(text, sizeof(text), "0:0,%.17g:%.17g", upper.Value, upper.Opacity);
  EXPECT_EQ(w->Description().RefOpacity, text);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  EXPECT_NE(w->View3D()->Image(), before);
  // The renderer uses it (the sidecar's description) and the scene keeps it.
  const std::string tf = w->Session().TransferFunctionJson()["reference_opacity"];
  EXPECT_EQ(tf.rfind("0:0,", 0), 0u) << tf;
  const std::string scene = Dir() + "/ramp-scene.json";
  w->SaveScene(scene);
  std::ifstream in(scene);
  EXPECT_EQ(nlohmann::json::parse(in)["ref-opacity"], text);
  // Dragging the lower point past the upper one stops it just below.
  Drag(ramp, ramp->ToWidget(ramp->Lower()).toPoint(), QPoint(static_cast<int>(r.right()), static_cast<int>(r.bottom())),
       Qt::LeftButton, Qt::NoModifier);
  EXPECT_LT(ramp->Lower().Value, ramp->Upper().Value);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
}

TEST(Viewer, ADragThatRestsRefinesBeforeTheRelease)
{
  auto w = OpenWindow();
  VolumeView * view = w->View3D();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, QPoint(60, 50));
  for (int i = 1; i <= 4; ++i)
    DragTo(view, QPoint(60 + 5 * i, 50));
  // The mouse rests, the button held: the full frame of the view comes without a release.
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  EXPECT_DOUBLE_EQ(w->Description().Azimuth, -10.0);
  // The release asks for nothing more: that frame is the view's full frame.
  const uint64_t requested = w->RequestedGeneration();
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, QPoint(80, 50));
  EXPECT_EQ(w->RequestedGeneration(), requested);
  EXPECT_TRUE(w->IsRefined());
}

TEST(Viewer, ACoarseFrameNeverReplacesTheFullFrameOfItsView)
{
  auto w = OpenWindow();
  const QImage full = w->View3D()->Image();
  auto coarse = std::make_shared<ViewerFrame>();
  coarse->Request = w->MakeRequest(false);
  coarse->Request.Generation = w->RequestedGeneration() + 1;
  coarse->Picture = w->Session().RenderFrame(coarse->Request).Picture;
  ASSERT_TRUE(coarse->Picture);
  w->OnFrame(coarse);
  EXPECT_EQ(w->View3D()->Image(), full);
  EXPECT_TRUE(w->IsRefined());
  // A coarse frame of another view is shown.
  QTest::keyClick(w.get(), Qt::Key_S);
  EXPECT_EQ(w->Description().View, "superior");
  auto other = std::make_shared<ViewerFrame>();
  other->Request = w->MakeRequest(false);
  other->Request.Generation = w->RequestedGeneration() + 1;
  other->Picture = coarse->Picture;
  w->OnFrame(other);
  EXPECT_NE(w->View3D()->Image(), full);
}

// A full frame that fails (an internal error in the worker) is reported, not dropped: the
// worker delivers it with its error, the window keeps its picture, says so in the status bar, and
// asks for that view's full frame again the next time (before, the failed request counted as one
// still in flight, and the view never refined until it changed).
TEST(Viewer, AFailedFullFrameIsReportedAndAskedForAgain)
{
  auto w = OpenWindow();
  {
    RenderWorker worker(w->Session());
    std::shared_ptr<ViewerFrame> got;
    QObject::connect(&worker, &RenderWorker::FrameReady, [&got](std::shared_ptr<ViewerFrame> f) { got = f; });
    ViewerFrameRequest bad = w->MakeRequest(true);
    bad.Step = -1.0; // the renderer refuses a negative step
    worker.Request(bad);
    EXPECT_TRUE(QTest::qWaitFor([&got] { return got != nullptr; }, 20000));
    ASSERT_TRUE(got);
    EXPECT_FALSE(got->Picture);
    EXPECT_FALSE(got->Error.empty());
  }
  const QImage shown = w->View3D()->Image();
  QTest::keyClick(w.get(), Qt::Key_S); // another view: its full frame is asked for
  w->RequestFrame(true);
  const uint64_t inFlight = w->RequestedGeneration();
  w->RequestFrame(true);
  ASSERT_EQ(w->RequestedGeneration(), inFlight); // a duplicate of the request in flight
  auto failed = std::make_shared<ViewerFrame>();
  failed->Request = w->MakeRequest(true);
  failed->Request.Generation = inFlight;
  failed->Error = "test failure";
  w->OnFrame(failed);
  EXPECT_EQ(w->View3D()->Image(), shown);
  EXPECT_TRUE(w->statusBar()->currentMessage().contains("test failure"));
  w->RequestFrame(true);
  EXPECT_EQ(w->RequestedGeneration(), inFlight + 1);
}

TEST(Viewer, SavedSceneRendersTheRefinedPictureBitForBit)
{
  RenderDescription d = TestDescription();
  d.Mode = "fused";
  d.Threshold = 0.9;
  auto w = OpenWindow(d);
  VolumeView * view = w->View3D();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, QPoint(100, 100));
  for (int i = 1; i <= 5; ++i)
    DragTo(view, QPoint(100 - 7 * i, 100 - 3 * i));
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, QPoint(65, 85));
  Drag(view, QPoint(100, 100), QPoint(113, 91), Qt::MiddleButton, Qt::NoModifier); // pan
  // A clip box drawn in the axial slice and a clip plane pushed in the sagittal one.
  SliceView * axial = w->Slice(SliceOrientation::Axial);
  const SliceGeometry ga = axial->Geometry();
  Drag(axial, WidgetPoint(axial, ga.CursorColumn - 9, ga.CursorRow - 7), WidgetPoint(axial, ga.CursorColumn + 8, ga.CursorRow + 10),
       Qt::LeftButton, Qt::ShiftModifier);
  SliceView * sagittal = w->Slice(SliceOrientation::Sagittal);
  const SliceGeometry gs = sagittal->Geometry();
  Drag(sagittal, WidgetPoint(sagittal, gs.CursorColumn, gs.CursorRow - 9), WidgetPoint(sagittal, gs.CursorColumn, gs.CursorRow - 5),
       Qt::LeftButton, Qt::ControlModifier);
  // The ramp editor's upper point dragged (the viewer's shortcut past BuildTransferFunctions).
  RampEditor * ramp = w->ReferenceRamp();
  const QRectF plot = ramp->PlotRect();
  Drag(ramp, ramp->ToWidget(ramp->Upper()).toPoint(),
       QPointF(plot.left() + 0.7 * plot.width(), plot.bottom() - 0.8 * plot.height()).toPoint(), Qt::LeftButton,
       Qt::NoModifier);
  ASSERT_EQ(w->Description().RefOpacity.rfind("0:0,", 0), 0u) << w->Description().RefOpacity;
  QTest::mouseClick(w->Slice(SliceOrientation::Coronal), Qt::LeftButton, Qt::NoModifier,
                    WidgetPoint(w->Slice(SliceOrientation::Coronal), w->Slice(SliceOrientation::Coronal)->Geometry().CursorColumn + 3,
                                w->Slice(SliceOrientation::Coronal)->Geometry().CursorRow + 2));
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  const std::string scene = Dir() + "/scene.json", picture = Dir() + "/rendered.png";
  w->SaveScene(scene);
  ASSERT_EQ(RunMain({ "render", "--scene", scene, "-o", picture }), 0);
  auto reader = itk::ImageFileReader<PictureType>::New();
  reader->SetFileName(picture);
  reader->Update();
  const PictureType * a = reader->GetOutput();
  const PictureType * b = w->RefinedPicture();
  ASSERT_EQ(a->GetBufferedRegion().GetSize(), b->GetBufferedRegion().GetSize());
  const std::size_t bytes = 3 * a->GetBufferedRegion().GetNumberOfPixels();
  EXPECT_EQ(std::memcmp(a->GetBufferPointer(), b->GetBufferPointer(), bytes), 0);
  // The scene holds the view: the camera, the cursor, the 3D view's size, the options.
  std::ifstream in(scene);
  const auto json = nlohmann::json::parse(in);
  EXPECT_EQ(json["size"], "240x200");
  EXPECT_DOUBLE_EQ(json["azimuth"].get<double>(), 17.5);
  EXPECT_DOUBLE_EQ(json["elevation"].get<double>(), -7.5);
  EXPECT_DOUBLE_EQ(json["threshold"].get<double>(), 0.9);
  EXPECT_EQ(json["cursor"], "3,0,-2"); // coronal: 3 pixels right (+x), 2 down (-z), 1 mm each
  EXPECT_TRUE(json.contains("pan"));
  EXPECT_EQ(json["clip-box"], "-9,8,-7,10,-24,24"); // axial: x and y from the drag, z the domain's
  // Sagittal: rows run against z (superior at the top); the drag went down from z = 9 to 5 mm, keeping z > 5.
  EXPECT_EQ(json["clip-plane"], nlohmann::json::array({ "z>5" }));
  EXPECT_EQ(json["ref-opacity"], w->Description().RefOpacity);
  // A screenshot at another size is the full picture of that size (as render --size).
  const std::string shot = Dir() + "/shot.png";
  w->SaveScreenshot(shot, 123, 77);
  auto shotReader = itk::ImageFileReader<PictureType>::New();
  shotReader->SetFileName(shot);
  shotReader->Update();
  EXPECT_EQ(shotReader->GetOutput()->GetBufferedRegion().GetSize(0), 123u);
  EXPECT_EQ(shotReader->GetOutput()->GetBufferedRegion().GetSize(1), 77u);
}

TEST(Viewer, ControlsChangeTheDescriptionAndRenderAgain)
{
  auto w = OpenWindow();
  const QImage before = w->View3D()->Image();
  auto * mode = w->findChild<QComboBox *>("mode");
  ASSERT_NE(mode, nullptr);
  mode->setCurrentText("reference");
  EXPECT_EQ(w->Description().Mode, "reference");
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
  EXPECT_NE(w->View3D()->Image(), before); // the fused ball has the dependent's hues, the reference alone none
  auto * depth = w->findChild<QDoubleSpinBox *>("search-depth");
  ASSERT_NE(depth, nullptr);
  depth->setValue(3.0);
  EXPECT_EQ(w->Description().SearchDepth, "3");
  depth->setValue(-1.0);
  EXPECT_EQ(w->Description().SearchDepth, "");
  auto * slope = w->findChild<QDoubleSpinBox *>("sigmoid-slope");
  ASSERT_NE(slope, nullptr);
  EXPECT_TRUE(slope->isEnabled()); // the default sigmoid's slope, from the data
  auto * threshold = w->findChild<QDoubleSpinBox *>("threshold");
  ASSERT_NE(threshold, nullptr);
  threshold->setValue(0.5);
  EXPECT_DOUBLE_EQ(w->Description().Threshold, 0.5);
  ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
}

TEST(Viewer, StartsAndQuitsWithoutWarnings)
{
  gMessages.clear();
  QtMessageHandler previous = qInstallMessageHandler(CaptureMessages);
  {
    auto w = OpenWindow();
    QTest::mouseClick(w->Slice(SliceOrientation::Axial), Qt::LeftButton, Qt::NoModifier, QPoint(50, 60));
    QTest::mouseClick(w->Slice(SliceOrientation::Axial), Qt::RightButton, Qt::NoModifier, QPoint(50, 60));
    QTest::keyClick(w.get(), Qt::Key_L);
    ASSERT_TRUE(WaitFor([&] { return w->IsRefined(); }));
    w->SetMaximised(1);
    EXPECT_FALSE(w->View3D()->isVisible());
    EXPECT_TRUE(w->Slice(SliceOrientation::Axial)->isVisible());
    w->SetMaximised(1);
    EXPECT_TRUE(w->View3D()->isVisible());
    w->close();
  }
  QApplication::processEvents();
  qInstallMessageHandler(previous);
  for (const QString & m : gMessages)
    ADD_FAILURE() << m.toStdString();
}

TEST(Viewer, BadFileInTheWindowShowsTheErrorInAMessageBox)
{
  auto w = OpenWindow();
  const auto cursor = w->Cursor();
  RenderDescription d = TestDescription();
  d.Reference = Dir() + "/missing.nii.gz";
  EXPECT_FALSE(w->OpenPair(d));
  auto * box = w->findChild<QMessageBox *>("depvrError");
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->isVisible());
  EXPECT_TRUE(box->text().startsWith("depvr: error: " + QString::fromStdString(d.Reference))) << box->text().toStdString();
  box->close();
  // The pair shown before stays.
  EXPECT_TRUE(w->Session().IsOpen());
  EXPECT_EQ(w->Cursor(), cursor);
  EXPECT_EQ(w->Description().Reference, TestPair().Reference);
  // An invalid option is refused the same way.
  EXPECT_FALSE(w->OpenPair([&] { RenderDescription e = TestDescription(); e.Mode = "nonsense"; return e; }()));
  const auto boxes = w->findChildren<QMessageBox *>("depvrError");
  ASSERT_FALSE(boxes.isEmpty());
  box = boxes.last();
  EXPECT_TRUE(box->text().startsWith("depvr: error: --mode")) << box->text().toStdString();
}

TEST(Viewer, BadFileOnTheCommandLineIsOneErrorLineAndStatus2)
{
  const std::string missing = Dir() + "/missing.nii.gz";
  for (const std::string & program : { std::string(DEPVR_VIEW_EXECUTABLE), std::string(DEPVR_EXECUTABLE) + " view" })
  {
    std::string out;
    EXPECT_EQ(RunCapturing(program + " --reference " + missing + " --dependent " + TestPair().Dependent, out), 2);
    EXPECT_EQ(out.rfind("depvr: error: " + missing, 0), 0u) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_EQ(RunCapturing(program + " --reference " + TestPair().Reference + " --dependent " + TestPair().Dependent +
                             " --mode nonsense",
                           out),
              2);
    EXPECT_EQ(out.rfind("depvr: error: --mode", 0), 0u) << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_EQ(RunCapturing(program + " --help", out), 0);
    EXPECT_NE(out.find("--benchmark"), std::string::npos);
  }
  // depvr without depvr-view beside it: one error line that says so, status 2.
  const std::string alone = Dir() + "/alone";
  ::mkdir(alone.c_str(), 0755);
  std::string out;
  ASSERT_EQ(RunCapturing("cp " + std::string(DEPVR_EXECUTABLE) + " " + alone + "/depvr", out), 0) << out;
  EXPECT_EQ(RunCapturing(alone + "/depvr view --reference " + TestPair().Reference, out), 2);
  EXPECT_EQ(out.rfind("depvr: error: view: the viewer is not built", 0), 0u) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}
} // namespace depvr

int
main(int argc, char ** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  // Qt warns without a runtime directory (ctest sets one; test discovery does not).
  const std::string runtime = std::string(DEPVR_VIEWER_TEST_DIR) + "/xdg-runtime";
  ::setenv("XDG_RUNTIME_DIR", runtime.c_str(), 0);
  QApplication app(argc, argv);
  return RUN_ALL_TESTS();
}
