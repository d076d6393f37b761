#ifndef depvrSliceView_h
#define depvrSliceView_h

#include "depvrOrthoSlice.h"
#include <QImage>
#include <QWidget>

namespace depvr
{
/** \class SliceView
 * \brief One fused slice (axial, coronal or sagittal) through the cursor, fitted into the widget
 * with square pixels and centred, with the lines of the other two slices, the L/R/A/P/S/I labels
 * of its edges and its name. A left click or drag puts the cursor on the slice pixel under the
 * mouse; a right drag changes the slice window of the reference (with Ctrl: of the dependent):
 * horizontal the width, vertical the level. \sa ViewerSession::Slice, ViewerWindow */
class SliceView : public QWidget
{
  Q_OBJECT
public:
  explicit SliceView(SliceOrientation orientation, QWidget * parent = nullptr);
  void
  SetSlice(const QImage & image, const SliceGeometry & geometry);
  SliceOrientation
  Orientation() const
  {
    return m_Orientation;
  }
  const SliceGeometry &
  Geometry() const
  {
    return m_Geometry;
  }
  /** The slice pixel under a widget point; false outside the slice. */
  bool
  PixelAt(const QPointF & point, long & column, long & row) const;
  /** Widget pixels per slice pixel, and the slice's top left corner in the widget. */
  double
  Scale() const;
  QPointF
  Origin() const;
  QSize
  sizeHint() const override
  {
    return QSize(256, 256);
  }

signals:
  void
  Clicked(long column, long row);
  void
  WindowDragged(QPoint delta, bool dependent);

protected:
  void
  paintEvent(QPaintEvent *) override;
  void
  mousePressEvent(QMouseEvent *) override;
  void
  mouseMoveEvent(QMouseEvent *) override;
  void
  mouseReleaseEvent(QMouseEvent *) override;

private:
  SliceOrientation m_Orientation;
  SliceGeometry m_Geometry;
  QImage m_Image;
  Qt::MouseButton m_Button{ Qt::NoButton };
  bool m_DependentWindow{ false };
  QPoint m_Last;
};

/** \class ColorBar
 * \brief The dependent's slice window in the fusion's map (as SlicePanel draws it): grey level 1 at
 * the top, 0 at the bottom, the window's bounds beside it. */
class ColorBar : public QWidget
{
  Q_OBJECT
public:
  explicit ColorBar(QWidget * parent = nullptr);
  void
  Set(FusionColorMapEnums::ColorMap map, double saturation, double low, double high);
  QSize
  sizeHint() const override
  {
    return QSize(70, 256);
  }

protected:
  void
  paintEvent(QPaintEvent *) override;

private:
  FusionColorMapEnums::ColorMap m_Map{ FusionColorMapEnums::ColorMap::HSV };
  double m_Saturation{ 1.0 }, m_Low{ 0.0 }, m_High{ 1.0 };
};
} // namespace depvr

#endif
