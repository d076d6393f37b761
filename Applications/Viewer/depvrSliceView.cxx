// A fused slice and the colour bar (depvrSliceView.h).
#include "depvrSliceView.h"

#include "depvrFusionColorMap.h"
#include "depvrPictures.h"
#include <QMouseEvent>
#include <QPainter>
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
  long c, r;
  if (m_Button == Qt::LeftButton && PixelAt(e->localPos(), c, r))
    emit Clicked(c, r);
}

void
SliceView::mouseMoveEvent(QMouseEvent * e)
{
  long c, r;
  if (m_Button == Qt::LeftButton && PixelAt(e->localPos(), c, r))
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
SliceView::mouseReleaseEvent(QMouseEvent *)
{
  m_Button = Qt::NoButton;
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
