// depvr view --benchmark (depvrViewerBenchmark.h).
#include "depvrViewerBenchmark.h"

#include "depvrViewerWindow.h"
#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMouseEvent>
#include <QTimer>
#include <algorithm>
#include <thread>
#include <time.h>

namespace depvr
{
namespace
{
/** Runs the event loop until pred() holds (or 30 s), sleeping in it between events (no polling:
 * the benchmark's own CPU time stays out of the measure). */
template <typename P>
bool
WaitFor(ViewerWindow & window, P pred)
{
  QElapsedTimer t;
  t.start();
  while (!pred())
  {
    QEventLoop loop;
    QObject::connect(&window, &ViewerWindow::FrameShown, &loop, &QEventLoop::quit);
    QTimer::singleShot(20, &loop, &QEventLoop::quit);
    loop.exec();
    if (t.elapsed() > 30000)
      return false;
  }
  return true;
}

/** CPU time of the whole process (all threads), ms: on a shared machine the refine's wall time
 * depends on the others' load, its CPU time does not. */
double
ProcessCpuMs()
{
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

void
Send(QWidget * w, QEvent::Type type, QPoint p, Qt::MouseButton button, Qt::MouseButtons buttons)
{
  QMouseEvent e(type, p, w->mapToGlobal(p), button, buttons, Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}
} // namespace

nlohmann::json
RunViewerBenchmark(ViewerWindow & window, unsigned int width, unsigned int height, int cycles, int moves,
                   int restMs)
{
  window.SetMaximised(0);
  VolumeView * view = window.View3D();
  view->setFixedSize(static_cast<int>(width), static_cast<int>(height));
  window.show();
  window.adjustSize();
  QApplication::processEvents();
  WaitFor(window, [&] { return window.IsRefined(); });
  std::vector<double> release, drag, coarse, releaseCpu, lastMove;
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
      WaitFor(window, [&] { return window.ShownGeneration() >= wanted; });
      ++frames;
    }
    drag.push_back(frames > 1 ? (frames - 1) * 1000.0 / std::max<qint64>(1, t.elapsed()) : 0.0);
    factors.push_back(window.CoarseFactor());
    QElapsedTimer rest;
    rest.start();
    if (restMs > 0)
    {
      QEventLoop loop; // the window's timers run meanwhile (the rest starts the refine)
      QTimer::singleShot(restMs, &loop, &QEventLoop::quit);
      loop.exec();
    }
    QElapsedTimer r;
    r.start();
    const double cpu = ProcessCpuMs();
    Send(view, QEvent::MouseButtonRelease, p, Qt::LeftButton, Qt::NoButton);
    WaitFor(window, [&] { return window.IsRefined(); });
    release.push_back(static_cast<double>(r.nsecsElapsed()) / 1e6);
    lastMove.push_back(static_cast<double>(rest.nsecsElapsed()) / 1e6);
    releaseCpu.push_back(ProcessCpuMs() - cpu);
    coarse.push_back(window.RefinedMilliseconds());
  }
  nlohmann::json out;
  out["window_3d"] = { width, height };
  out["cycles"] = cycles;
  out["moves_per_drag"] = moves;
  out["rest_before_release_ms"] = restMs;
  out["last_move_to_refined_ms"] = lastMove; // the rest plus release_to_refined_ms
  out["drag_fps"] = drag;
  out["coarse_factor_at_end"] = factors;
  out["release_to_refined_ms"] = release;
  out["full_frame_render_ms"] = coarse;
  out["release_to_refined_cpu_ms"] = releaseCpu; // all threads: about twice the wall time on 2 idle cores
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
