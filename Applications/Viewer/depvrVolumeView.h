#ifndef depvrVolumeView_h
#define depvrVolumeView_h

#include "depvrViewerSession.h"
#include <QImage>
#include <QPoint>
#include <QWidget>

namespace depvr
{
/** \class VolumeView
 * \brief The 3D view: shows the frames the render worker makes, scaled to the widget (a coarse
 * frame is smaller), and turns the mouse into camera moves: left drag rotates, the wheel zooms, a
 * click (a press and release less than a few pixels apart) picks. Its picture pixels are the
 * widget's pixels: a full frame is rendered at the widget's size. \sa RenderWorker, ViewerWindow */
class VolumeView : public QWidget
{
  Q_OBJECT
public:
  explicit VolumeView(QWidget * parent = nullptr);
  void
  ShowFrame(const ViewerFrame & frame);
  const QImage &
  Image() const
  {
    return m_Image;
  }
  QSize
  sizeHint() const override
  {
    return QSize(512, 512);
  }
  /** A press and release closer than this (pixels) is a click, not a drag. */
  static constexpr int kClickTolerance = 3;

signals:
  void
  Dragged(QPoint delta, bool pan); // since the previous move
  void
  DragFinished();
  void
  Clicked(QPoint pixel);
  void
  Wheeled(int angleDelta);
  void
  Resized();

protected:
  void
  paintEvent(QPaintEvent *) override;
  void
  mousePressEvent(QMouseEvent *) override;
  void
  mouseMoveEvent(QMouseEvent *) override;
  void
  mouseReleaseEvent(QMouseEvent *) override;
  void
  wheelEvent(QWheelEvent *) override;
  void
  resizeEvent(QResizeEvent *) override;

private:
  QImage m_Image;
  QPoint m_Press, m_Last;
  bool m_Pressed{ false }, m_Dragging{ false }, m_Pan{ false };
};

/** The picture as a QImage (RGB888, copied). */
QImage
ToQImage(const PictureType * picture);

} // namespace depvr

#endif
