// A fused slice and the colour bar (depvrSliceView.h).
#include "depvrSliceView.h"

#include "depvrFusionColorMap.h"
#include "depvrPictures.h"
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
constexpr int kCursorGap = 4; // the lines stop this many slice pixels from the cursor (as SlicePanel)
const QColor kLineColor(255, 220, 0);
} // namespace

SliceView::SliceView(SliceOrientation orientation, QWidget * parent)
  : QWidget(parent)
  , m_Orientation(orientation)
{
  setAttribute(Qt::WA_OpaquePaintEvent);
  setMinimumSize(64, 64);
  setFocusPolicy(Qt::StrongFocus);
}

void
SliceView::SetSlice(const QImage & image, const SliceGeometry & geometry)
{
  m_Image = image;
  m_Geometry = geometry;
  update();
}

double
SliceView::Scale() const
{
  if (m_Image.isNull())
    return 1.0;
  return std::min(static_cast<double>(width()) / m_Image.width(), static_cast<double>(height()) / m_Image.height());
}

QPointF
SliceView::Origin() const
{
  const double s = Scale();
  return QPointF(0.5 * (width() - s * m_Image.width()), 0.5 * (height() - s * m_Image.height()));
}

bool
SliceView::PixelAt(const QPointF & point, long & column, long & row) const
{
  if (m_Image.isNull())
    return false;
  const double s = Scale();
  const QPointF o = Origin();
  column = static_cast<long>(std::floor((point.x() - o.x()) / s));
  row = static_cast<long>(std::floor((point.y() - o.y()) / s));
  return column >= 0 && row >= 0 && column < m_Image.width() && row < m_Image.height();
}

std::array<double, 3>
SliceView::PixelCentreAt(const QPointF & point) const
{
  const double s = Scale();
  const QPointF o = Origin();
  const long w = std::max(1, m_Image.width()), h = std::max(1, m_Image.height());
  const long column = std::min(w - 1, std::max(0L, static_cast<long>(std::floor((point.x() - o.x()) / s))));
  const long row = std::min(h - 1, std::max(0L, static_cast<long>(std::floor((point.y() - o.y()) / s))));
  return m_Geometry.Point(column, row);
}

void
SliceView::SetClipRegion(const std::array<double, 6> & box)
{
  m_ClipRegion = box;
  update();
}

void
SliceView::paintEvent(QPaintEvent *)
{
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (m_Image.isNull())
    return;
  const double s = Scale();
  const QPointF o = Origin();
  const QRectF target(o, QSizeF(s * m_Image.width(), s * m_Image.height()));
  p.drawImage(target, m_Image); // nearest neighbour: slice pixels stay square
  // The clip region: what lies outside it is dimmed, its edges drawn (pixel edges: a bound at a
  // pixel centre keeps that pixel).
  const bool clipped = std::any_of(m_ClipRegion.begin(), m_ClipRegion.end(), [](double b) { return std::isfinite(b); });
  if (clipped)
  {
    auto widgetX = [&](double mm) {
      const double column = m_Geometry.CursorColumn + (mm - m_Geometry.Cursor[m_Geometry.HorizontalAxis]) /
                                                        (m_Geometry.HorizontalSign * m_Geometry.Spacing);
      return o.x() + s * (column + 0.5);
    };
    auto widgetY = [&](double mm) {
      const double row = m_Geometry.CursorRow + (mm - m_Geometry.Cursor[m_Geometry.VerticalAxis]) /
                                                  (m_Geometry.VerticalSign * m_Geometry.Spacing);
      return o.y() + s * (row + 0.5);
    };
    auto clampX = [&](double x) { return std::min(target.right(), std::max(target.left(), x)); };
    auto clampY = [&](double y) { return std::min(target.bottom(), std::max(target.top(), y)); };
    const int h = m_Geometry.HorizontalAxis, v = m_Geometry.VerticalAxis, n = m_Geometry.NormalAxis;
    const double x0 = clampX(widgetX(m_ClipRegion[2 * h])), x1 = clampX(widgetX(m_ClipRegion[2 * h + 1]));
    const double y0 = clampY(widgetY(m_ClipRegion[2 * v])), y1 = clampY(widgetY(m_ClipRegion[2 * v + 1]));
    const double c = m_Geometry.Cursor[n];
    QPainterPath outside;
    outside.addRect(target);
    if (c >= m_ClipRegion[2 * n] && c <= m_ClipRegion[2 * n + 1])
    {
      QPainterPath inside;
      inside.addRect(QRectF(QPointF(std::min(x0, x1), std::min(y0, y1)), QPointF(std::max(x0, x1), std::max(y0, y1))));
      outside = outside.subtracted(inside);
      p.setPen(QPen(QColor(0, 200, 255), 1));
      p.drawPath(inside);
    }
    p.fillPath(outside, QColor(0, 0, 0, 140));
  }
  // The lines of the other two slices through the cursor pixel's centre, broken around it.
  const double cx = o.x() + s * (m_Geometry.CursorColumn + 0.5), cy = o.y() + s * (m_Geometry.CursorRow + 0.5);
  const double gap = s * kCursorGap;
  p.setPen(QPen(kLineColor, 1));
  p.drawLine(QPointF(target.left(), cy), QPointF(cx - gap, cy));
  p.drawLine(QPointF(cx + gap, cy), QPointF(target.right(), cy));
  p.drawLine(QPointF(cx, target.top()), QPointF(cx, cy - gap));
  p.drawLine(QPointF(cx, cy + gap), QPointF(cx, target.bottom()));
  // The edges' labels and the slice's name.
  const auto labels = m_Geometry.EdgeLabels();
  QFont font = p.font();
  font.setBold(true);
  font.setPixelSize(14);
  p.setFont(font);
  p.setPen(Qt::white);
  const QRectF r = target.adjusted(4, 4, -4, -4);
  p.drawText(r, Qt::AlignLeft | Qt::AlignVCenter, QString(QChar(labels[0])));
  p.drawText(r, Qt::AlignRight | Qt::AlignVCenter, QString(QChar(labels[1])));
  p.drawText(r, Qt::AlignHCenter | Qt::AlignTop, QString(QChar(labels[2])));
  p.drawText(r, Qt::AlignHCenter | Qt::AlignBottom, QString(QChar(labels[3])));
  font.setBold(false);
  font.setPixelSize(11);
  p.setFont(font);
  p.drawText(rect().adjusted(4, 2, -4, -2), Qt::AlignLeft | Qt::AlignTop, QString::fromStdString(ToString(m_Orientation)));
}

void
SliceView::mousePressEvent(QMouseEvent * e)
{
  m_Button = e->button();
  m_Last = e->pos();
  m_DependentWindow = e->modifiers() & Qt::ControlModifier;
  m_LeftDrag = LeftDrag::Cursor;
  if (m_Button == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier))
    m_LeftDrag = LeftDrag::ClipBox;
  else if (m_Button == Qt::LeftButton && (e->modifiers() & Qt::ControlModifier))
    m_LeftDrag = LeftDrag::ClipPlane;
  if (m_LeftDrag != LeftDrag::Cursor)
  {
    m_PressPoint = PixelCentreAt(e->localPos());
    return;
  }
  long c, r;
  if (m_Button == Qt::LeftButton && PixelAt(e->localPos(), c, r))
    emit Clicked(c, r);
}

void
SliceView::mouseMoveEvent(QMouseEvent * e)
{
  long c, r;
  if (m_Button == Qt::LeftButton && m_LeftDrag != LeftDrag::Cursor)
    emit ClipDragged(m_LeftDrag, m_PressPoint, PixelCentreAt(e->localPos()), false);
  else if (m_Button == Qt::LeftButton && PixelAt(e->localPos(), c, r))
    emit Clicked(c, r);
  else if (m_Button == Qt::RightButton)
  {
    const QPoint delta = e->pos() - m_Last;
    m_Last = e->pos();
    if (!delta.isNull())
      emit WindowDragged(delta, m_DependentWindow);
  }
}

void
SliceView::mouseReleaseEvent(QMouseEvent * e)
{
  if (m_Button == Qt::LeftButton && m_LeftDrag != LeftDrag::Cursor)
    emit ClipDragged(m_LeftDrag, m_PressPoint, PixelCentreAt(e->localPos()), true);
  m_Button = Qt::NoButton;
  m_LeftDrag = LeftDrag::Cursor;
}

ColorBar::ColorBar(QWidget * parent)
  : QWidget(parent)
{
  setFixedWidth(70);
}

void
ColorBar::Set(FusionColorMapEnums::ColorMap map, double saturation, double low, double high)
{
  m_Map = map;
  m_Saturation = saturation;
  m_Low = low;
  m_High = high;
  update();
}

void
ColorBar::paintEvent(QPaintEvent *)
{
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  const int top = 16, bottom = height() - 16, barWidth = 16;
  const double grey = ColorBarReferenceGrey(m_Map);
  for (int y = top; y <= bottom; ++y)
  {
    const double g = bottom > top ? 1.0 - static_cast<double>(y - top) / (bottom - top) : 1.0;
    const auto c = FusionColor(m_Map, grey, g, true, m_Saturation);
    p.setPen(QColor(ToByte(c[0]), ToByte(c[1]), ToByte(c[2])));
    p.drawLine(4, y, 4 + barWidth, y);
  }
  p.setPen(Qt::white);
  QFont font = p.font();
  font.setPixelSize(11);
  p.setFont(font);
  p.drawText(QRect(0, 0, width(), top), Qt::AlignCenter, QString::number(m_High, 'g', 3));
  p.drawText(QRect(0, bottom, width(), height() - bottom), Qt::AlignCenter, QString::number(m_Low, 'g', 3));
  p.save();
  p.translate(4 + barWidth + 14, 0.5 * (top + bottom));
  p.rotate(-90);
  p.drawText(QRect(-100, -8, 200, 16), Qt::AlignCenter, tr("dependent window"));
  p.restore();
}
} // namespace depvr
