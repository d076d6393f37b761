#ifndef depvrSliceView_h
#define depvrSliceView_h

#include "depvrOrthoSlice.h"
#include <QImage>
#include <QWidget>
#include <array>
#include <cmath>

namespace depvr
{
/** \class SliceView
 * \brief One fused slice (axial, coronal or sagittal) through the cursor, fitted into the widget
 * with square pixels and centred, with the lines of the other two slices, the L/R/A/P/S/I labels
 * of its edges and its name. A left click or drag puts the cursor on the slice pixel under the
 * mouse; a right drag changes the slice window of the reference (with Ctrl: of the dependent):
 * horizontal the width, vertical the level. Shift + left drag draws the clip box's rectangle, Ctrl +
 * left drag pushes a clip plane (ClipDragged: the slice pixel centres, LPS mm, of the press and of
 * the mouse now); the clip region is shown, the rest dimmed. \sa ViewerSession::Slice, ViewerWindow */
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
  /** The centre (LPS mm) of the slice pixel under a widget point, the nearest edge pixel outside. */
  std::array<double, 3>
  PixelCentreAt(const QPointF & point) const;
  /** The clip region shown (the description's clip box narrowed by its planes, LPS mm, infinite
   * bounds for none). */
  void
  SetClipRegion(const std::array<double, 6> & box);
  /** What a left drag does. */
  enum class LeftDrag
  {
    Cursor,
    ClipBox,
    ClipPlane
  };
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
  void
  ClipDragged(depvr::SliceView::LeftDrag what, std::array<double, 3> from, std::array<double, 3> to, bool finished);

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
  LeftDrag m_LeftDrag{ LeftDrag::Cursor };
  std::array<double, 3> m_PressPoint{ { 0, 0, 0 } };
  std::array<double, 6> m_ClipRegion{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL } };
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
