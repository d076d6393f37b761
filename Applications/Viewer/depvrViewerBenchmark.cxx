// depvr view --benchmark (depvrViewerBenchmark.h).
#include "depvrViewerBenchmark.h"

#include "depvrViewerWindow.h"
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <algorithm>
#include <thread>

namespace depvr
{
namespace
{
/** Runs the event loop until pred() holds (or 30 s). */
template <typename P>
bool
WaitFor(P pred)
{
  QElapsedTimer t;
  t.start();
  while (!pred())
  {
    QApplication::processEvents(QEventLoop::AllEvents, 5);
    if (!pred())
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    if (t.elapsed() > 30000)
      return false;
  }
  return true;
}

void
Send(QWidget * w, QEvent::Type type, QPoint p, Qt::MouseButton button, Qt::MouseButtons buttons)
{
  QMouseEvent e(type, p, w->mapToGlobal(p), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}
} // namespace

nlohmann::json
RunViewerBenchmark(ViewerWindow & window, unsigned int width, unsigned int height, int cycles, int moves)
{
  window.SetMaximised(0);
  VolumeView * view = window.View3D();
  view->setFixedSize(static_cast<int>(width), static_cast<int>(height));
  window.show();
  window.adjustSize();
  QApplication::processEvents();
  WaitFor([&] { return window.IsRefined(); });
  std::vector<double> release, drag, coarse;
  std::vector<int> factors;
  const QPoint centre(static_cast<int>(width / 2), static_cast<int>(height / 2));
  for (int c = 0; c < cycles; ++c)
  {
    QPoint p = centre - QPoint(2 * moves, 0);
    Send(view, QEvent::MouseButtonPress, p, Qt::LeftButton, Qt::LeftButton);
    QElapsedTimer t;
    t.start();
    int frames = 0;
    for (int i = 0; i < moves; ++i)
    {
      p += QPoint(4, 0);
      Send(view, QEvent::MouseMove, p, Qt::NoButton, Qt::LeftButton);
      const uint64_t wanted = window.RequestedGeneration();
      if (i == 0)
        t.restart(); // the first move only starts the drag (the click tolerance)
      WaitFor([&] { return window.ShownGeneration() >= wanted; });
      ++frames;
    }
    drag.push_back(frames > 1 ? (frames - 1) * 1000.0 / std::max<qint64>(1, t.elapsed()) : 0.0);
    factors.push_back(window.CoarseFactor());
    QElapsedTimer r;
    r.start();
    Send(view, QEvent::MouseButtonRelease, p, Qt::LeftButton, Qt::NoButton);
    WaitFor([&] { return window.IsRefined(); });
    release.push_back(static_cast<double>(r.nsecsElapsed()) / 1e6);
    coarse.push_back(window.RefinedMilliseconds());
  }
  nlohmann::json out;
  out["window_3d"] = { width, height };
  out["cycles"] = cycles;
  out["moves_per_drag"] = moves;
  out["drag_fps"] = drag;
  out["coarse_factor_at_end"] = factors;
  out["release_to_refined_ms"] = release;
  out["full_frame_render_ms"] = coarse;
  auto sorted = release;
  std::sort(sorted.begin(), sorted.end());
  auto fps = drag;
  std::sort(fps.begin(), fps.end());
  out["median_drag_fps"] = fps[fps.size() / 2];
  out["median_release_to_refined_ms"] = sorted[sorted.size() / 2];
  out["max_release_to_refined_ms"] = sorted.back();
  return out;
}
} // namespace depvr
