// The 3D view (depvrVolumeView.h).
#include "depvrVolumeView.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <cstring>

namespace depvr
{
QImage
ToQImage(const PictureType * picture)
{
  const auto size = picture->GetBufferedRegion().GetSize();
  QImage image(static_cast<int>(size[0]), static_cast<int>(size[1]), QImage::Format_RGB888);
  const auto * data = reinterpret_cast<const unsigned char *>(picture->GetBufferPointer());
  for (int y = 0; y < image.height(); ++y)
    std::memcpy(image.scanLine(y), data + static_cast<std::size_t>(y) * size[0] * 3, size[0] * 3);
  return image;
}

VolumeView::VolumeView(QWidget * parent)
  : QWidget(parent)
{
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMouseTracking(false);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(64, 64);
}

void
VolumeView::ShowFrame(const ViewerFrame & frame)
{
  m_Image = ToQImage(frame.Picture);
  update();
}

void
VolumeView::paintEvent(QPaintEvent *)
{
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (m_Image.isNull())
    return;
  // A coarse frame is stretched over the whole view; a full one covers it pixel for pixel.
  p.setRenderHint(QPainter::SmoothPixmapTransform, m_Image.size() != size());
  p.drawImage(rect(), m_Image);
}

void
VolumeView::mousePressEvent(QMouseEvent * e)
{
  if (e->button() != Qt::LeftButton && e->button() != Qt::MiddleButton)
    return;
  m_Pressed = true;
  m_Dragging = false;
  m_Pan = e->button() == Qt::MiddleButton || (e->modifiers() & Qt::ShiftModifier);
  m_Press = m_Last = e->pos();
}

void
VolumeView::mouseMoveEvent(QMouseEvent * e)
{
  if (!m_Pressed)
    return;
  if (!m_Dragging && (e->pos() - m_Press).manhattanLength() < kClickTolerance)
    return;
  m_Dragging = true;
  const QPoint delta = e->pos() - m_Last;
  m_Last = e->pos();
  if (!delta.isNull())
    emit Dragged(delta, m_Pan);
}

void
VolumeView::mouseReleaseEvent(QMouseEvent * e)
{
  if (!m_Pressed)
    return;
  m_Pressed = false;
  if (m_Dragging)
  {
    const QPoint delta = e->pos() - m_Last;
    if (!delta.isNull())
      emit Dragged(delta, m_Pan);
    m_Dragging = false;
    emit DragFinished();
  }
  else if (!m_Pan)
  {
    emit Clicked(e->pos());
  }
}

void
VolumeView::wheelEvent(QWheelEvent * e)
{
  emit Wheeled(e->angleDelta().y());
}

void
VolumeView::resizeEvent(QResizeEvent *)
{
  emit Resized();
}
} // namespace depvr
