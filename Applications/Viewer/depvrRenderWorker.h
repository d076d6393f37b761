#ifndef depvrRenderWorker_h
#define depvrRenderWorker_h

#include "depvrViewerSession.h"
#include <QObject>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace depvr
{
/** \class RenderWorker
 * \brief Renders the 3D view's frames in a thread of its own, so that the window never waits.
 *
 * One request waits at a time: a newer one replaces it (the latest camera wins). A full frame
 * still rendering when a request arrives is stale: it is not delivered. It is not interrupted
 * either: ITK 5.2's pool threader, asked to abort, throws while the picture's other pieces still run
 * on the pool and write into the filter's outputs, which the next frame reuses. Coarse frames are always delivered (while the mouse moves, requests come
 * faster than frames, and dropping every coarse frame would freeze the view). FrameReady is
 * emitted in the thread of the worker's QObject (the GUI's). \sa ViewerSession */
class RenderWorker : public QObject
{
  Q_OBJECT
public:
  explicit RenderWorker(ViewerSession & session, QObject * parent = nullptr);
  ~RenderWorker() override;
  void
  Request(const ViewerFrameRequest & request);
  /** True while a frame renders or waits. */
  bool
  Busy() const;

signals:
  void
  FrameReady(std::shared_ptr<depvr::ViewerFrame> frame);

private:
  void
  Loop();
  ViewerSession & m_Session;
  mutable std::mutex m_Mutex;
  std::condition_variable m_Wake;
  std::optional<ViewerFrameRequest> m_Pending;
  bool m_Rendering{ false }, m_Stop{ false };
  std::thread m_Thread;
};
} // namespace depvr

#endif
