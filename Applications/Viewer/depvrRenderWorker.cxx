// The 3D view's render thread (depvrRenderWorker.h).
#include "depvrRenderWorker.h"

#include "depvrError.h"
#include <QMetaObject>
#include <iostream>

namespace depvr
{
RenderWorker::RenderWorker(ViewerSession & session, QObject * parent)
  : QObject(parent)
  , m_Session(session)
{
  m_Thread = std::thread([this] { Loop(); });
}

RenderWorker::~RenderWorker()
{
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    m_Stop = true;
    m_Pending.reset();
  }
  m_Wake.notify_all();
  m_Thread.join();
}

void
RenderWorker::Request(const ViewerFrameRequest & request)
{
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    m_Pending = request;
  }
  m_Wake.notify_one();
}

bool
RenderWorker::Busy() const
{
  std::lock_guard<std::mutex> lock(m_Mutex);
  return m_Rendering || m_Pending.has_value();
}

void
RenderWorker::Loop()
{
  for (;;)
  {
    ViewerFrameRequest request;
    {
      std::unique_lock<std::mutex> lock(m_Mutex);
      m_Wake.wait(lock, [this] { return m_Stop || m_Pending.has_value(); });
      if (m_Stop)
        return;
      request = *m_Pending;
      m_Pending.reset();
      m_Rendering = true;
    }
    auto frame = std::make_shared<ViewerFrame>();
    try
    {
      *frame = m_Session.RenderFrame(request);
    }
    catch (const std::exception & e)
    {
      // The options were validated when applied; a failure here is internal. It is delivered
      // too: the window must learn that this view's full frame will not come, or it would never
      // ask for it again (it asks once per view).
      std::cerr << "depvr: error: internal: " << e.what() << std::endl;
      frame->Request = request;
      frame->Error = e.what();
      frame->Picture = nullptr;
    }
    bool deliver;
    {
      std::lock_guard<std::mutex> lock(m_Mutex);
      m_Rendering = false;
      deliver = (frame->Picture || !frame->Error.empty()) && !m_Stop && !(request.Full && m_Pending.has_value());
    }
    if (deliver)
      QMetaObject::invokeMethod(
        this, [this, frame] { emit FrameReady(frame); }, Qt::QueuedConnection);
  }
}
} // namespace depvr
