#ifndef depvrRampEditor_h
#define depvrRampEditor_h

#include <QPointF>
#include <QRectF>
#include <QWidget>
#include <array>

namespace depvr
{
/** \class RampEditor
 * \brief The transfer-function editor of the reference's opacity ramp: the ramp as a line from
 * its lower point to its upper point (grey value across, over the reference's range; opacity per
 * mm up, 0 to 1), flat beyond them as the piecewise-linear function is. Either point is dragged
 * with the left button; each move emits RampChanged (finished on release). The window turns it
 * into --ref-opacity "V0:A0,V1:A1". \sa ViewerWindow */
class RampEditor : public QWidget
{
  Q_OBJECT
public:
  /** A point of the ramp: grey value and opacity per mm. */
  struct Point
  {
    double Value{ 0.0 }, Opacity{ 0.0 };
  };
  explicit RampEditor(QWidget * parent = nullptr);
  /** The value range across (the reference's) and the two points shown. */
  void
  Set(double low, double high, const Point & lower, const Point & upper);
  Point
  Lower() const
  {
    return m_Points[0];
  }
  Point
  Upper() const
  {
    return m_Points[1];
  }
  /** The plot's rectangle in the widget: value `low` at its left edge, `high` at its right,
   * opacity 1 at its top, 0 at its bottom. */
  QRectF
  PlotRect() const;
  /** The widget point of a value and opacity, and back. */
  QPointF
  ToWidget(const Point & p) const;
  Point
  FromWidget(const QPointF & w) const;
  /** A press closer than this (pixels) to a point grabs it. */
  static constexpr double kGrabRadius = 8.0;
  QSize
  sizeHint() const override
  {
    return QSize(220, 110);
  }

signals:
  void
  RampChanged(depvr::RampEditor::Point lower, depvr::RampEditor::Point upper, bool finished);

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
  double m_Low{ 0.0 }, m_High{ 1.0 };
  std::array<Point, 2> m_Points{ { { 0.0, 0.0 }, { 1.0, 1.0 } } };
  int m_Grabbed{ -1 };
};
} // namespace depvr

#endif
