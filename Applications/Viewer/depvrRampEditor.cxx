// The reference ramp's editor (depvrRampEditor.h).
#include "depvrRampEditor.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace depvr
{
namespace
{
constexpr double kMargin = 10.0; // pixels around the plot, so that the points at its edges can be grabbed
}

RampEditor::RampEditor(QWidget * parent)
  : QWidget(parent)
{
  setMinimumSize(120, 70);
  setObjectName("ref-ramp");
}

void
RampEditor::Set(double low, double high, const Point & lower, const Point & upper)
{
  m_Low = low;
  m_High = high > low ? high : low + 1.0;
  m_Points = { { lower, upper } };
  update();
}

QRectF
RampEditor::PlotRect() const
{
  return QRectF(kMargin, kMargin, std::max(1.0, width() - 2 * kMargin), std::max(1.0, height() - 2 * kMargin - 12.0));
}

QPointF
RampEditor::ToWidget(const Point & p) const
{
  const QRectF r = PlotRect();
  return QPointF(r.left() + r.width() * (p.Value - m_Low) / (m_High - m_Low), r.bottom() - r.height() * p.Opacity);
}

RampEditor::Point
RampEditor::FromWidget(const QPointF & w) const
{
  const QRectF r = PlotRect();
  const double x = std::min(1.0, std::max(0.0, (w.x() - r.left()) / r.width()));
  const double y = std::min(1.0, std::max(0.0, (r.bottom() - w.y()) / r.height()));
  return { m_Low + x * (m_High - m_Low), y };
}

void
RampEditor::paintEvent(QPaintEvent *)
{
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(30, 30, 30));
  const QRectF r = PlotRect();
  p.setPen(QColor(90, 90, 90));
  p.drawRect(r);
  const QPointF a = ToWidget(m_Points[0]), b = ToWidget(m_Points[1]);
  p.setPen(QPen(Qt::white, 1.5));
  // Flat beyond the points, as PiecewiseLinearTransferFunction holds its end values.
  p.drawLine(QPointF(r.left(), a.y()), a);
  p.drawLine(a, b);
  p.drawLine(b, QPointF(r.right(), b.y()));
  for (int i = 0; i < 2; ++i)
  {
    const QPointF c = ToWidget(m_Points[i]);
    p.setBrush(i == m_Grabbed ? QColor(255, 220, 0) : QColor(0, 200, 255));
    p.setPen(Qt::black);
    p.drawEllipse(c, 4.5, 4.5);
  }
  p.setPen(Qt::lightGray);
  QFont font = p.font();
  font.setPixelSize(10);
  p.setFont(font);
  const QRectF labels(r.left(), r.bottom() + 1, r.width(), 12);
  // The range at the edges; the ramp's points between.
  p.drawText(labels, Qt::AlignLeft | Qt::AlignVCenter, QString::number(m_Low, 'g', 4));
  p.drawText(labels, Qt::AlignRight | Qt::AlignVCenter, QString::number(m_High, 'g', 4));
  p.drawText(labels, Qt::AlignHCenter | Qt::AlignVCenter,
             QString("%1 to %2, %3/mm")
               .arg(m_Points[0].Value, 0, 'g', 4)
               .arg(m_Points[1].Value, 0, 'g', 4)
               .arg(m_Points[1].Opacity, 0, 'g', 3));
}

void
RampEditor::mousePressEvent(QMouseEvent * e)
{
  m_Grabbed = -1;
  if (e->button() != Qt::LeftButton)
    return;
  double best = kGrabRadius;
  for (int i = 1; i >= 0; --i) // the upper point wins where both are close (a steep ramp)
  {
    const QPointF d = ToWidget(m_Points[i]) - e->localPos();
    const double distance = std::hypot(d.x(), d.y());
    if (distance <= best)
    {
      best = distance;
      m_Grabbed = i;
    }
  }
  update();
}

void
RampEditor::mouseMoveEvent(QMouseEvent * e)
{
  if (m_Grabbed < 0)
    return;
  Point p = FromWidget(e->localPos());
  // The lower point stays below the upper one (a ramp needs V0 < V1), by a thousandth of the range.
  const double gap = 1e-3 * (m_High - m_Low);
  if (m_Grabbed == 0)
    p.Value = std::min(p.Value, m_Points[1].Value - gap);
  else
    p.Value = std::max(p.Value, m_Points[0].Value + gap);
  m_Points[m_Grabbed] = p;
  update();
  emit RampChanged(m_Points[0], m_Points[1], false);
}

void
RampEditor::mouseReleaseEvent(QMouseEvent *)
{
  if (m_Grabbed < 0)
    return;
  m_Grabbed = -1;
  update();
  emit RampChanged(m_Points[0], m_Points[1], true);
}
} // namespace depvr
