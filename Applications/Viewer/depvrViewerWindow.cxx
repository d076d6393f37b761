// The viewer's window (depvrViewerWindow.h).
#include "depvrViewerWindow.h"

#include "depvrError.h"
#include "depvrSceneFile.h"
#include "depvrVolumeIO.h"
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QPushButton>
#include <QStatusBar>
#include <QUrl>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace depvr
{
namespace
{
/** A number as text that parses back to the same double (the scene must reproduce the view). */
std::string
Exact(double x)
{
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

std::string
CursorText(const std::array<double, 3> & c)
{
  return Exact(c[0]) + "," + Exact(c[1]) + "," + Exact(c[2]);
}

std::string
BoxText(const std::array<double, 6> & b)
{
  std::string s;
  for (int i = 0; i < 6; ++i)
    s += (i ? "," : "") + Exact(b[i]);
  return s;
}

/** The first and last point of an opacity text "v:a,v:a,..." (the editor's ramp). */
bool
RampPoints(const std::string & text, RampEditor::Point & lower, RampEditor::Point & upper)
{
  std::vector<RampEditor::Point> points;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
  {
    RampEditor::Point p;
    char colon = 0;
    std::istringstream one(item);
    if (!(one >> p.Value >> colon >> p.Opacity) || colon != ':')
      return false;
    points.push_back(p);
  }
  if (points.size() < 2)
    return false;
  lower = points.front();
  upper = points.back();
  return true;
}

const char * const kModes[] = { "fused", "reference", "dependent", "independent", "intermix", "mip", "average" };
const char * const kFusions[] = { "hsv", "weighted", "perceptual" };
} // namespace

ViewerWindow::ViewerWindow(std::unique_ptr<ViewerSession> session, QWidget * parent)
  : QMainWindow(parent)
  , m_Session(std::move(session))
{
  m_Worker = std::make_unique<RenderWorker>(*m_Session);
  connect(m_Worker.get(), &RenderWorker::FrameReady, this, &ViewerWindow::OnFrame);
  m_RefineTimer.setSingleShot(true);
  m_RefineTimer.setInterval(150); // after the last wheel step
  connect(&m_RefineTimer, &QTimer::timeout, this, [this] { RequestFrame(true); });
  // A drag whose mouse rests starts refining then: by the release the full frame is under way or
  // shown. Should the mouse move again, that frame is stale (dropped, not interrupted: the next
  // coarse frame waits for it, a hitch of one full frame at most).
  m_PauseTimer.setSingleShot(true);
  m_PauseTimer.setInterval(kPauseRefineMs);
  connect(&m_PauseTimer, &QTimer::timeout, this, [this] {
    if (m_Dragging)
      RequestFrame(true);
  });
  m_ResizeTimer.setSingleShot(true);
  m_ResizeTimer.setInterval(100);
  connect(&m_ResizeTimer, &QTimer::timeout, this, [this] { RequestFrame(true); });
  BuildInterface();
  if (m_Session->IsOpen())
  {
    m_D = m_Session->Description();
    m_Cursor = m_Session->DomainCentre();
    if (!m_D.Cursor.empty())
    {
      RenderPlan checked;
      ValidateRenderDescription(m_D, RenderCommand::View, checked);
      m_Cursor = { { checked.Cursor[0], checked.Cursor[1], checked.Cursor[2] } };
    }
    RenderPlan checked;
    ValidateRenderDescription(m_D, RenderCommand::View, checked);
    AdoptCamera(checked);
    m_D.Cursor = CursorText(m_Cursor);
    m_Session->Apply(m_D);
    SyncControls();
    RefreshSlices();
    RefreshStatus();
    RequestFrame(true);
  }
}

ViewerWindow::~ViewerWindow()
{
  m_Worker.reset(); // the thread stops before the session goes
}

void
ViewerWindow::BuildInterface()
{
  setWindowTitle("depvr view");
  setAcceptDrops(true);
  auto * central = new QWidget(this);
  auto * row = new QHBoxLayout(central);
  row->setContentsMargins(0, 0, 0, 0);
  auto * grid = new QGridLayout();
  grid->setSpacing(2);
  m_View3D = new VolumeView(central);
  m_Slices[0] = new SliceView(SliceOrientation::Axial, central);
  m_Slices[1] = new SliceView(SliceOrientation::Coronal, central);
  m_Slices[2] = new SliceView(SliceOrientation::Sagittal, central);
  grid->addWidget(m_View3D, 0, 0);
  grid->addWidget(m_Slices[0], 0, 1);
  grid->addWidget(m_Slices[1], 1, 0);
  grid->addWidget(m_Slices[2], 1, 1);
  row->addLayout(grid, 1);
  m_ColorBar = new ColorBar(central);
  row->addWidget(m_ColorBar);
  setCentralWidget(central);
  m_Status = new QLabel(this);
  statusBar()->addWidget(m_Status, 1);
  m_FrameStatus = new QLabel(this);
  statusBar()->addPermanentWidget(m_FrameStatus);

  connect(m_View3D, &VolumeView::Dragged, this, [this](QPoint delta, bool pan) {
    if (!m_Session->IsOpen())
      return;
    m_Dragging = true;
    m_PauseTimer.stop();
    if (pan)
    {
      // The picture follows the mouse: the focal point moves against the drag, in the view plane,
      // by the full frame's pixel spacing per widget pixel (as VTK's and Slicer's pan).
      const CameraFrame f = m_Session->FrameOf(MakeRequest(true));
      for (int a = 0; a < 3; ++a)
        m_Pan[a] += f.PixelSpacing * (-delta.x() * f.Right[a] + delta.y() * f.Up[a]);
      m_D.Pan = CursorText(m_Pan);
      RequestFrame(false);
      return;
    }
    m_D.Azimuth -= kDegreesPerPixel * delta.x();
    m_D.Elevation = std::max(-90.0, std::min(90.0, m_D.Elevation + kDegreesPerPixel * delta.y()));
    RequestFrame(false);
  });
  connect(m_View3D, &VolumeView::DragFinished, this, [this] {
    m_Dragging = false;
    m_PauseTimer.stop();
    RequestFrame(true);
  });
  connect(m_View3D, &VolumeView::Clicked, this, &ViewerWindow::On3DClicked);
  connect(m_View3D, &VolumeView::Wheeled, this, [this](int angle) {
    if (!m_Session->IsOpen())
      return;
    m_D.Zoom = std::max(1e-3, std::min(1e3, m_D.Zoom * std::pow(1.1, angle / 120.0)));
    RequestFrame(false);
    m_RefineTimer.start();
  });
  connect(m_View3D, &VolumeView::Resized, this, [this] {
    if (m_Session->IsOpen())
      m_ResizeTimer.start();
  });
  for (SliceView * s : m_Slices)
  {
    connect(s, &SliceView::Clicked, this, [this, s](long c, long r) { OnSliceClicked(s->Orientation(), c, r); });
    connect(s, &SliceView::WindowDragged, this, &ViewerWindow::OnWindowDragged);
    connect(s, &SliceView::ClipDragged, this,
            [this, s](SliceView::LeftDrag what, std::array<double, 3> from, std::array<double, 3> to, bool finished) {
              OnClipDragged(s->Orientation(), what, from, to, finished);
            });
  }
  BuildControls();

  QMenu * file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open pair..."), this, &ViewerWindow::OpenDialog, QKeySequence::Open);
  file->addAction(tr("Save &scene..."), this, &ViewerWindow::SceneDialog, QKeySequence::Save);
  file->addAction(tr("Save screens&hot..."), this, &ViewerWindow::ScreenshotDialog, QKeySequence(Qt::CTRL + Qt::Key_P));
  file->addAction(tr("&Quit"), this, &QWidget::close, QKeySequence::Quit);
  QMenu * view = menuBar()->addMenu(tr("&View"));
  const char * names[] = { "Grid", "3D", "Axial", "Coronal", "Sagittal" };
  for (int i = -1; i < 4; ++i)
    view->addAction(tr(names[i + 1]), this, [this, i] { SetMaximised(i); }, QKeySequence(Qt::Key_F1 + i + 1));
  resize(1200, 900);
}

void
ViewerWindow::BuildControls()
{
  auto * dock = new QDockWidget(tr("Controls"), this);
  dock->setObjectName("controls");
  auto * panel = new QWidget(dock);
  auto * form = new QFormLayout(panel);
  m_Mode = new QComboBox(panel);
  for (const char * m : kModes)
    m_Mode->addItem(m);
  m_Fusion = new QComboBox(panel);
  for (const char * f : kFusions)
    m_Fusion->addItem(f);
  m_Display = new QComboBox(panel);
  m_Display->addItem("radiological");
  m_Display->addItem("neurological");
  m_Threshold = new QDoubleSpinBox(panel);
  m_Threshold->setRange(0.01, 1.0);
  m_Threshold->setSingleStep(0.01);
  m_Threshold->setDecimals(3);
  m_Saturation = new QDoubleSpinBox(panel);
  m_Saturation->setRange(0.0, 1.0);
  m_Saturation->setSingleStep(0.05);
  m_Step = new QDoubleSpinBox(panel);
  m_Step->setRange(0.05, 10.0);
  m_Step->setSingleStep(0.05);
  m_Step->setDecimals(3);
  m_Shading = new QCheckBox(panel);
  m_ReferenceWeight = new QDoubleSpinBox(panel);
  m_ReferenceWeight->setRange(0.0, 1.0);
  m_ReferenceWeight->setSingleStep(0.05);
  m_SearchDepth = new QDoubleSpinBox(panel);
  m_SearchDepth->setRange(-1.0, 1000.0);
  m_SearchDepth->setSingleStep(1.0);
  m_SearchDepth->setSpecialValueText(tr("off")); // the minimum, -1: no --search-depth
  m_SigmoidOffset = new QDoubleSpinBox(panel);
  m_SigmoidOffset->setRange(-1e9, 1e9);
  m_SigmoidOffset->setDecimals(4);
  m_SigmoidSlope = new QDoubleSpinBox(panel);
  m_SigmoidSlope->setRange(-1e9, 1e9);
  m_SigmoidSlope->setDecimals(4);
  m_Mode->setObjectName("mode");
  m_Fusion->setObjectName("fusion");
  m_Display->setObjectName("display");
  m_Threshold->setObjectName("threshold");
  m_Saturation->setObjectName("saturation");
  m_Step->setObjectName("step");
  m_Shading->setObjectName("shading");
  m_ReferenceWeight->setObjectName("weights");
  m_SearchDepth->setObjectName("search-depth");
  m_SigmoidOffset->setObjectName("sigmoid-offset");
  m_SigmoidSlope->setObjectName("sigmoid-slope");
  form->addRow(tr("mode"), m_Mode);
  form->addRow(tr("fusion"), m_Fusion);
  form->addRow(tr("saturation"), m_Saturation);
  form->addRow(tr("threshold"), m_Threshold);
  form->addRow(tr("step (mm)"), m_Step);
  form->addRow(tr("shading"), m_Shading);
  form->addRow(tr("weight of the reference"), m_ReferenceWeight);
  form->addRow(tr("search depth (mm)"), m_SearchDepth);
  form->addRow(tr("sigmoid offset"), m_SigmoidOffset);
  form->addRow(tr("sigmoid slope"), m_SigmoidSlope);
  form->addRow(tr("slices"), m_Display);
  m_Ramp = new RampEditor(panel);
  form->addRow(tr("reference opacity"), m_Ramp);
  connect(m_Ramp, &RampEditor::RampChanged, this,
          [this](RampEditor::Point lower, RampEditor::Point upper, bool finished) {
            OnRampChanged(lower, upper, finished);
          });
  auto * clear = new QPushButton(tr("clear clipping (C)"), panel);
  clear->setObjectName("clear-clipping");
  form->addRow(clear);
  connect(clear, &QPushButton::clicked, this, &ViewerWindow::ClearClipping);
  dock->setWidget(panel);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  connect(m_Mode, &QComboBox::currentTextChanged, this, [this](const QString & t) {
    ChangeOptions([&](RenderDescription & d) { d.Mode = t.toStdString(); });
  });
  connect(m_Fusion, &QComboBox::currentTextChanged, this, [this](const QString & t) {
    ChangeOptions([&](RenderDescription & d) { d.Fusion = t.toStdString(); });
  });
  connect(m_Display, &QComboBox::currentTextChanged, this, [this](const QString & t) {
    ChangeOptions([&](RenderDescription & d) { d.Display = t.toStdString(); });
  });
  connect(m_Threshold, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { ChangeOptions([&](RenderDescription & d) { d.Threshold = v; }); });
  connect(m_Saturation, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { ChangeOptions([&](RenderDescription & d) { d.Saturation = v; }); });
  connect(m_Step, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { ChangeOptions([&](RenderDescription & d) { d.Step = v; }); });
  connect(m_ReferenceWeight, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    ChangeOptions([&](RenderDescription & d) { d.Weights = Exact(v) + "," + Exact(1.0 - v); });
  });
  connect(m_SearchDepth, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    ChangeOptions([&](RenderDescription & d) { d.SearchDepth = v < 0.0 ? std::string() : Exact(v); });
  });
  auto sigmoid = [this](double) {
    ChangeOptions([&](RenderDescription & d) {
      d.DepSigmoid = Exact(m_SigmoidOffset->value()) + "," + Exact(m_SigmoidSlope->value());
    });
  };
  connect(m_SigmoidOffset, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, sigmoid);
  connect(m_SigmoidSlope, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, sigmoid);
  connect(m_Shading, &QCheckBox::toggled, this,
          [this](bool on) { ChangeOptions([&](RenderDescription & d) { d.Shading = on ? "on" : "off"; }); });
}

void
ViewerWindow::SyncControls()
{
  m_Syncing = true;
  m_Mode->setCurrentText(QString::fromStdString(m_D.Mode));
  m_Fusion->setCurrentText(QString::fromStdString(m_D.Fusion));
  m_Display->setCurrentText(QString::fromStdString(m_D.Display));
  m_Threshold->setValue(m_D.Threshold);
  m_Saturation->setValue(m_D.Saturation);
  m_Step->setValue(m_D.Step);
  m_Shading->setChecked(m_D.Shading == "on");
  {
    RenderPlan checked;
    try
    {
      ValidateRenderDescription(m_D, RenderCommand::View, checked);
      m_ReferenceWeight->setValue(checked.Weights.empty() ? 0.5 : checked.Weights[0]);
      m_SearchDepth->setValue(m_D.SearchDepth.empty() ? -1.0 : checked.SearchDepth);
    }
    catch (const std::exception &)
    {
    }
  }
  // The sigmoid in use: the user's, or the default from the data (the sidecar's description).
  const nlohmann::json tf = m_Session->IsOpen() ? m_Session->TransferFunctionJson() : nlohmann::json();
  const bool sigmoid = tf.contains("dependent_sigmoid");
  m_SigmoidOffset->setEnabled(sigmoid);
  m_SigmoidSlope->setEnabled(sigmoid);
  if (sigmoid)
  {
    m_SigmoidOffset->setValue(tf["dependent_sigmoid"]["offset"].get<double>());
    m_SigmoidSlope->setValue(tf["dependent_sigmoid"]["slope"].get<double>());
  }
  // The reference ramp: the user's --ref-opacity to the last bit, or the default from the data.
  RampEditor::Point lower, upper;
  const bool ramp = m_Session->IsOpen() && m_D.RefMaterials.empty() &&
                    (m_D.RefOpacity.empty() ? tf.contains("reference_opacity") &&
                                                RampPoints(tf["reference_opacity"].get<std::string>(), lower, upper)
                                            : RampPoints(m_D.RefOpacity, lower, upper));
  m_Ramp->setEnabled(ramp);
  if (ramp)
  {
    // The ramp applies to the reference as rendered: a --ref-window or gradient weighting maps it
    // onto [0, 1] first.
    const auto range = (!m_D.RefWindow.empty() || m_D.GradientWeight > 0.0) ? std::array<double, 2>{ { 0.0, 1.0 } }
                                                                             : m_Session->ReferenceRange();
    m_Ramp->Set(std::min(range[0], lower.Value), std::max(range[1], upper.Value), lower, upper);
  }
  m_Syncing = false;
}

bool
ViewerWindow::ChangeOptions(const std::function<void(RenderDescription &)> & change, bool full)
{
  if (m_Syncing || !m_Session->IsOpen())
    return false;
  RenderDescription d = m_D;
  change(d);
  try
  {
    m_Session->Apply(d);
  }
  catch (const std::exception & e)
  {
    ShowError(QString("depvr: error: ") + e.what());
    SyncControls(); // back to what is shown
    return false;
  }
  m_D = d;
  ++m_OptionsGeneration;
  RequestFrame(full);
  RefreshSlices();
  RefreshStatus();
  return true;
}

void
ViewerWindow::AdoptCamera(const RenderPlan & checked)
{
  m_Pan = checked.Pan;
}

bool
ViewerWindow::OpenPair(const RenderDescription & description)
{
  RenderDescription d = description;
  try
  {
    m_Session->Open(d);
    d = m_Session->Description();
    RenderPlan checked;
    ValidateRenderDescription(d, RenderCommand::View, checked);
    m_Cursor = checked.Cursor.empty() ? m_Session->DomainCentre()
                                      : std::array<double, 3>{ { checked.Cursor[0], checked.Cursor[1], checked.Cursor[2] } };
    d.Cursor = CursorText(m_Cursor);
    m_Session->Apply(d);
    AdoptCamera(checked);
  }
  catch (const std::exception & e)
  {
    ShowError(QString("depvr: error: ") + e.what());
    return false;
  }
  m_D = d;
  ++m_OptionsGeneration;
  m_ShownFull = false;
  SyncControls();
  RefreshSlices();
  RefreshStatus();
  RequestFrame(true);
  return true;
}

RenderDescription
ViewerWindow::Description() const
{
  RenderDescription d = m_D;
  d.Size = std::to_string(std::max(1, m_View3D->width())) + "x" + std::to_string(std::max(1, m_View3D->height()));
  return d;
}

ViewerFrameRequest
ViewerWindow::MakeRequest(bool full) const
{
  ViewerFrameRequest r;
  r.Azimuth = m_D.Azimuth;
  r.Elevation = m_D.Elevation;
  r.Zoom = m_D.Zoom;
  r.Pan = m_Pan;
  const unsigned int w = static_cast<unsigned int>(std::max(1, m_View3D->width()));
  const unsigned int h = static_cast<unsigned int>(std::max(1, m_View3D->height()));
  r.Full = full;
  const unsigned int f = full ? 1u : static_cast<unsigned int>(m_CoarseFactor);
  r.Width = std::max(1u, w / f);
  r.Height = std::max(1u, h / f);
  // A longer step in proportion: opacity is per mm (DESIGN.md 2), so the picture keeps its look.
  r.Step = m_D.Step * f;
  std::ostringstream key;
  key << Exact(r.Azimuth) << ' ' << Exact(r.Elevation) << ' ' << Exact(r.Zoom) << ' ' << CursorText(r.Pan) << ' ' << m_D.View << ' ' << w << 'x'
      << h << ' ' << m_OptionsGeneration << ' ' << m_D.Cursor;
  r.ViewKey = key.str();
  return r;
}

void
ViewerWindow::RequestFrame(bool full)
{
  if (!m_Session->IsOpen())
    return;
  ViewerFrameRequest r = MakeRequest(full);
  // The full frame of this view is asked for already (a rest in the drag, then the release): a
  // second request would make the first stale and render it twice.
  if (full && r.ViewKey == m_FullRequestKey && m_ShownGeneration <= m_Generation &&
      (m_ShownGeneration < m_Generation || (m_ShownFull && m_ShownKey == r.ViewKey)))
    return;
  m_FullRequestKey = full ? r.ViewKey : std::string();
  r.Generation = ++m_Generation;
  m_Worker->Request(r);
}

bool
ViewerWindow::IsRefined() const
{
  return m_Session->IsOpen() && m_ShownFull && m_ShownKey == MakeRequest(true).ViewKey &&
         m_ShownGeneration == m_Generation;
}

void
ViewerWindow::OnFrame(std::shared_ptr<ViewerFrame> frame)
{
  const ViewerFrameRequest & r = frame->Request;
  if (!frame->Picture)
  {
    // Failed: the picture shown stays, and the next request for this view is not taken for a
    // duplicate of one in flight.
    if (r.ViewKey == m_FullRequestKey)
      m_FullRequestKey.clear();
    statusBar()->showMessage(tr("the 3D frame failed: %1").arg(QString::fromStdString(frame->Error)), 5000);
    return;
  }
  if (r.Generation < m_ShownGeneration)
    return; // older than what is shown
  if (!r.Full && m_ShownFull && r.ViewKey == m_ShownKey)
    return; // never a coarser picture of the view whose full picture is shown
  if (!r.Full)
  {
    // Keep the drag at about 30 frames a second: a frame of more than 25 ms coarsens the next,
    // one of less than 8 ms refines it (factor 2 to 8 of the size, the step in proportion).
    m_LastCoarseMs = frame->Milliseconds;
    if (frame->Milliseconds > 25.0 && m_CoarseFactor < 8)
      ++m_CoarseFactor;
    else if (frame->Milliseconds < 8.0 && m_CoarseFactor > 2)
      --m_CoarseFactor;
  }
  m_ShownGeneration = r.Generation;
  m_ShownFull = r.Full;
  m_ShownKey = r.ViewKey;
  m_ShownCamera = frame->Frame;
  if (r.Full)
  {
    m_RefinedPicture = frame->Picture;
    m_RefinedMs = frame->Milliseconds;
  }
  m_View3D->ShowFrame(*frame);
  RefreshStatus();
  if (!r.Full && m_Dragging)
    m_PauseTimer.start();
  emit FrameShown(r.Full);
}

void
ViewerWindow::SetCursor(const std::array<double, 3> & lps)
{
  const std::array<double, 3> old = m_Cursor;
  m_Cursor = lps;
  if (!ChangeOptions([&](RenderDescription & d) { d.Cursor = CursorText(lps); }))
    m_Cursor = old;
}

void
ViewerWindow::OnSliceClicked(SliceOrientation o, long column, long row)
{
  SetCursor(Slice(o)->Geometry().Point(column, row));
}

void
ViewerWindow::On3DClicked(QPoint pixel)
{
  if (!m_Session->IsOpen() || pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= m_View3D->width() ||
      pixel.y() >= m_View3D->height())
    return;
  // The pick of a full frame of this view (`depvr pick`): where the ray terminates.
  const auto result = m_Session->Pick(MakeRequest(true), static_cast<unsigned int>(pixel.x()),
                                      static_cast<unsigned int>(pixel.y()));
  if (!result.Terminated)
  {
    statusBar()->showMessage(tr("the ray of this pixel does not terminate: the cursor stays"), 3000);
    return;
  }
  SetCursor({ { result.TerminationPoint[0], result.TerminationPoint[1], result.TerminationPoint[2] } });
}

void
ViewerWindow::OnWindowDragged(QPoint delta, bool dependent)
{
  if (!m_Session->IsOpen())
    return;
  // As ITK-SNAP: horizontal widens the window, vertical moves its level; a window pixel moves by
  // 1/256 of the window.
  auto w = dependent ? m_Session->DependentWindow() : m_Session->ReferenceWindow();
  const double width = w[1] - w[0], level = 0.5 * (w[0] + w[1]);
  const double newWidth = std::max(1e-6 * std::max(1.0, std::abs(level)), width * std::pow(1.01, delta.x()));
  const double newLevel = level - width * delta.y() / 256.0;
  w = { { newLevel - 0.5 * newWidth, newLevel + 0.5 * newWidth } };
  try
  {
    if (dependent)
      m_Session->SetSliceWindows(m_Session->ReferenceWindow(), w);
    else
      m_Session->SetSliceWindows(w, m_Session->DependentWindow());
  }
  catch (const std::exception & e)
  {
    ShowError(QString("depvr: error: ") + e.what());
  }
  RefreshSlices();
}

void
ViewerWindow::OnClipDragged(SliceOrientation o, SliceView::LeftDrag what, const std::array<double, 3> & from,
                            const std::array<double, 3> & to, bool finished)
{
  if (!m_Session->IsOpen())
    return;
  const SliceGeometry & g = Slice(o)->Geometry();
  const int h = g.HorizontalAxis, v = g.VerticalAxis;
  if (what == SliceView::LeftDrag::ClipBox)
  {
    // The rectangle of the press and the mouse (slice pixel centres, which the box keeps) sets the
    // box's bounds on the slice's two axes; the normal axis keeps the box's bounds, or the
    // reference domain's.
    if (from[h] == to[h] || from[v] == to[v])
      return; // no area yet
    std::array<double, 6> box = DomainBox(m_Session->Reference());
    if (!m_D.ClipBox.empty())
    {
      try
      {
        box = BoxOption(m_D.ClipBox, "--clip-box");
      }
      catch (const std::exception &)
      {
      }
    }
    for (int a : { h, v })
    {
      box[2 * a] = std::min(from[a], to[a]);
      box[2 * a + 1] = std::max(from[a], to[a]);
    }
    ChangeOptions([&](RenderDescription & d) { d.ClipBox = BoxText(box); }, finished);
    return;
  }
  // A clip plane across the axis the drag mostly follows, through the mouse, keeping the side the
  // drag came from: what the plane passes over is cut away.
  const int axis = std::abs(to[h] - from[h]) >= std::abs(to[v] - from[v]) ? h : v;
  if (to[axis] == from[axis])
    return;
  const std::string plane = std::string(1, "xyz"[axis]) + (to[axis] > from[axis] ? "<" : ">") + Exact(to[axis]);
  ChangeOptions([&](RenderDescription & d) { d.ClipPlanes = { plane }; }, finished);
}

void
ViewerWindow::ClearClipping()
{
  ChangeOptions([](RenderDescription & d) {
    d.ClipBox.clear();
    d.ClipPlanes.clear();
  });
}

void
ViewerWindow::OnRampChanged(const RampEditor::Point & lower, const RampEditor::Point & upper, bool finished)
{
  ChangeOptions(
    [&](RenderDescription & d) {
      d.RefOpacity = Exact(lower.Value) + ":" + Exact(lower.Opacity) + "," + Exact(upper.Value) + ":" + Exact(upper.Opacity);
    },
    finished);
}

void
ViewerWindow::RefreshSlices()
{
  if (!m_Session->IsOpen())
    return;
  RenderPlan checked;
  try
  {
    ValidateRenderDescription(m_D, RenderCommand::View, checked);
  }
  catch (const std::exception &)
  {
  }
  for (SliceView * s : m_Slices)
    s->SetClipRegion(checked.ClipBox);
  for (SliceView * s : m_Slices)
  {
    SliceGeometry g;
    const PictureType::Pointer picture = m_Session->Slice(s->Orientation(), m_Cursor, m_D.Display == "radiological", g);
    s->SetSlice(ToQImage(picture), g);
  }
  const auto w = m_Session->DependentWindow();
  m_ColorBar->Set(m_Session->SliceColorMap(), m_D.Saturation, w[0], w[1]);
}

QString
ViewerWindow::StatusText() const
{
  return m_Status->text();
}

void
ViewerWindow::RefreshStatus()
{
  if (!m_Session->IsOpen())
  {
    m_Status->setText(tr("no pair: File > Open, or drop the files here"));
    return;
  }
  const CursorReport r = m_Session->ReportAt(m_Cursor);
  auto value = [](double v) { return std::isnan(v) ? QString("outside") : QString::number(v, 'g', 5); };
  auto index = [](const std::array<long, 3> & i, bool inside) {
    return inside ? QString("[%1 %2 %3]").arg(i[0]).arg(i[1]).arg(i[2]) : QString("outside");
  };
  m_FrameStatus->setText(m_ShownFull ? QString("3D full, %1 ms").arg(m_RefinedMs, 0, 'f', 0)
                                     : QString("3D coarse 1/%1").arg(m_CoarseFactor));
  m_Status->setText(QString("LPS %1 %2 %3  RAS %4 %5 %6 mm   reference %7 %8   dependent %9 %10")
                      .arg(r.LPS[0], 0, 'f', 2)
                      .arg(r.LPS[1], 0, 'f', 2)
                      .arg(r.LPS[2], 0, 'f', 2)
                      .arg(r.RAS[0], 0, 'f', 2)
                      .arg(r.RAS[1], 0, 'f', 2)
                      .arg(r.RAS[2], 0, 'f', 2)
                      .arg(index(r.ReferenceIndex, r.InsideReference))
                      .arg(value(r.ReferenceValue))
                      .arg(index(r.DependentIndex, r.InsideDependent))
                      .arg(value(r.DependentValue)));
}

void
ViewerWindow::SetMaximised(int view)
{
  m_Maximised = (view == m_Maximised) ? -1 : view;
  QWidget * views[] = { m_View3D, m_Slices[0], m_Slices[1], m_Slices[2] };
  for (int i = 0; i < 4; ++i)
    views[i]->setVisible(m_Maximised < 0 || m_Maximised == i);
}

void
ViewerWindow::SaveScene(const std::string & path) const
{
  const RenderDescription d = Description();
  AtomicOutputs files;
  files.WriteText(ToSceneJson(d, RenderCommand::Render).dump(2) + "\n", path);
  files.Commit();
}

void
ViewerWindow::SaveScreenshot(const std::string & path, unsigned int width, unsigned int height)
{
  if (!m_Session->IsOpen())
    throw UserError("screenshot", "no pair is open");
  CheckOutputPath(path, "screenshot", true, false);
  ViewerFrameRequest r = MakeRequest(true);
  r.Width = width;
  r.Height = height;
  const ViewerFrame frame = m_Session->RenderFrame(r);
  if (!frame.Picture)
    throw UserError("screenshot", "the render was interrupted");
  AtomicOutputs files;
  files.Write(frame.Picture, path);
  files.Commit();
  RequestFrame(true); // the renderer is back at the view's size for the next frame
}

void
ViewerWindow::ShowError(const QString & text)
{
  auto * box = new QMessageBox(QMessageBox::Critical, tr("depvr view"), text, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setObjectName("depvrError");
  box->open();
}

void
ViewerWindow::keyPressEvent(QKeyEvent * e)
{
  const char * view = nullptr;
  switch (e->key())
  {
    case Qt::Key_A: view = "anterior"; break;
    case Qt::Key_P: view = "posterior"; break;
    case Qt::Key_L: view = "left"; break;
    case Qt::Key_R: view = "right"; break;
    case Qt::Key_S: view = "superior"; break;
    case Qt::Key_I: view = "inferior"; break;
    case Qt::Key_C: ClearClipping(); return;
    case Qt::Key_M:
    {
      QWidget * under = QApplication::widgetAt(QCursor::pos());
      QWidget * views[] = { m_View3D, m_Slices[0], m_Slices[1], m_Slices[2] };
      int which = 0;
      for (int i = 0; i < 4; ++i)
        if (under == views[i] || views[i]->hasFocus())
          which = i;
      SetMaximised(which);
      return;
    }
    default: QMainWindow::keyPressEvent(e); return;
  }
  // A named view starts afresh: no turn and no pan (the zoom stays).
  const Vector3d pan = m_Pan;
  m_Pan = { { 0, 0, 0 } };
  if (!ChangeOptions([&](RenderDescription & d) {
        d.View = view;
        d.Azimuth = 0.0;
        d.Elevation = 0.0;
        d.Pan.clear();
      }))
    m_Pan = pan;
}

void
ViewerWindow::dragEnterEvent(QDragEnterEvent * e)
{
  if (e->mimeData()->hasUrls())
    e->acceptProposedAction();
}

void
ViewerWindow::dropEvent(QDropEvent * e)
{
  // Two volumes: the reference, then the dependent; one volume: a new dependent; a .tfm: the transform.
  std::vector<std::string> volumes, transforms;
  for (const QUrl & url : e->mimeData()->urls())
  {
    const std::string path = url.toLocalFile().toStdString();
    (path.size() > 4 && path.compare(path.size() - 4, 4, ".tfm") == 0 ? transforms : volumes).push_back(path);
  }
  RenderDescription d = m_D;
  d.Cursor.clear();
  if (volumes.size() >= 2)
  {
    d.Reference = volumes[0];
    d.Dependent = volumes[1];
    d.Transform.clear();
  }
  else if (volumes.size() == 1)
  {
    d.Dependent = volumes[0];
    d.Transform.clear();
  }
  if (!transforms.empty())
    d.Transform = transforms[0];
  e->acceptProposedAction();
  OpenPair(d);
}

void
ViewerWindow::OpenDialog()
{
  const QString reference = QFileDialog::getOpenFileName(this, tr("Reference volume (MRI)"));
  if (reference.isEmpty())
    return;
  const QString dependent = QFileDialog::getOpenFileName(this, tr("Dependent volume (PET)"));
  if (dependent.isEmpty())
    return;
  RenderDescription d = m_D;
  d.Reference = reference.toStdString();
  d.Dependent = dependent.toStdString();
  d.Transform = QFileDialog::getOpenFileName(this, tr("Transform (cancel for none)"), QString(), "*.tfm").toStdString();
  d.Cursor.clear();
  OpenPair(d);
}

void
ViewerWindow::SceneDialog()
{
  const QString path = QFileDialog::getSaveFileName(this, tr("Save scene"), "scene.json", "*.json");
  if (path.isEmpty())
    return;
  try
  {
    SaveScene(path.toStdString());
  }
  catch (const std::exception & e)
  {
    ShowError(QString("depvr: error: ") + e.what());
  }
}

void
ViewerWindow::ScreenshotDialog()
{
  const QString path = QFileDialog::getSaveFileName(this, tr("Save screenshot"), "view.png", "*.png");
  if (path.isEmpty())
    return;
  bool ok = false;
  const QString size = QInputDialog::getText(this, tr("Screenshot size"), tr("WxH pixels"), QLineEdit::Normal,
                                             QString("%1x%2").arg(m_View3D->width()).arg(m_View3D->height()), &ok);
  if (!ok)
    return;
  try
  {
    const auto s = ParseSize(size.toStdString());
    SaveScreenshot(path.toStdString(), static_cast<unsigned int>(s[0]), static_cast<unsigned int>(s[1]));
  }
  catch (const std::exception & e)
  {
    ShowError(QString("depvr: error: ") + e.what());
  }
}
} // namespace depvr
