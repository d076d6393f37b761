#include "depvrPlot.h"

#include "depvrBitmapFont.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace depvr
{
namespace
{
struct Canvas
{
  PictureType * Image;
  int W, H;
  void
  Set(int x, int y, const std::array<unsigned char, 3> & c)
  {
    if (x < 0 || y < 0 || x >= W || y >= H)
      return;
    auto & p = Image->GetBufferPointer()[static_cast<std::size_t>(y) * W + x];
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  }
  void
  Line(int x0, int y0, int x1, int y1, const std::array<unsigned char, 3> & c, int thick = 1)
  {
    const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0)) + 1;
    for (int i = 0; i <= n; ++i)
    {
      const int x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * i / n;
      for (int dx = 0; dx < thick; ++dx)
        for (int dy = 0; dy < thick; ++dy)
          Set(x + dx, y + dy, c);
    }
  }
  void
  Marker(int x, int y, const std::array<unsigned char, 3> & c, bool hollow)
  {
    for (int dx = -4; dx <= 4; ++dx)
      for (int dy = -4; dy <= 4; ++dy)
      {
        const int r2 = dx * dx + dy * dy;
        if (r2 <= 16 && (!hollow || r2 >= 7))
          Set(x + dx, y + dy, c);
      }
  }
  void
  Text(int x, int y, const std::string & s, const std::array<unsigned char, 3> & c, int scale = 2)
  {
    DrawText(Image, x, y, s, c, scale);
  }
};

std::string
Decade(int e)
{
  char buffer[32];
  if (e >= 0 && e <= 4)
    std::snprintf(buffer, sizeof(buffer), "%.0f", std::pow(10.0, e));
  else
    std::snprintf(buffer, sizeof(buffer), "1e%d", e);
  return buffer;
}
} // namespace

std::vector<std::size_t>
ParetoFront(const std::vector<std::array<double, 2>> & points)
{
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j)
    {
      dominated = j != i && points[j][0] <= points[i][0] && points[j][1] <= points[i][1] &&
                  (points[j][0] < points[i][0] || points[j][1] < points[i][1]);
    }
    if (!dominated)
      front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) { return points[a][0] < points[b][0]; });
  return front;
}

PictureType::Pointer
LogLogPlot(const std::vector<PlotSeries> & series, const std::string & xLabel, const std::string & yLabel,
           unsigned int width, unsigned int height)
{
  auto image = PictureType::New();
  PictureType::RegionType region;
  PictureType::SizeType size{ { width, height } };
  region.SetSize(size);
  image->SetRegions(region);
  image->Allocate();
  PictureType::PixelType white;
  white.Fill(255);
  image->FillBuffer(white);
  Canvas canvas{ image, static_cast<int>(width), static_cast<int>(height) };

  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (const auto & s : series)
    for (const auto & p : s.Points)
      if (p[0] > 0 && p[1] > 0 && std::isfinite(p[0]) && std::isfinite(p[1]))
      {
        x0 = std::min(x0, std::log10(p[0]));
        x1 = std::max(x1, std::log10(p[0]));
        y0 = std::min(y0, std::log10(p[1]));
        y1 = std::max(y1, std::log10(p[1]));
      }
  if (!(x1 >= x0))
  {
    x0 = 0, x1 = 1, y0 = -3, y1 = 0;
  }
  x0 = std::floor(x0 - 0.05), x1 = std::ceil(x1 + 0.05);
  y0 = std::floor(y0 - 0.05), y1 = std::ceil(y1 + 0.05);
  const int left = 90, right = static_cast<int>(width) - 30, top = 30, bottom = static_cast<int>(height) - 70;
  auto px = [&](double v) { return left + static_cast<int>((std::log10(v) - x0) / (x1 - x0) * (right - left)); };
  auto py = [&](double v) { return bottom - static_cast<int>((std::log10(v) - y0) / (y1 - y0) * (bottom - top)); };
  const std::array<unsigned char, 3> black{ { 0, 0, 0 } }, grey{ { 220, 220, 220 } };
  for (int e = static_cast<int>(x0); e <= static_cast<int>(x1); ++e)
  {
    const int x = px(std::pow(10.0, e));
    canvas.Line(x, top, x, bottom, grey);
    canvas.Text(x - 8, bottom + 10, Decade(e), black);
  }
  for (int e = static_cast<int>(y0); e <= static_cast<int>(y1); ++e)
  {
    const int y = py(std::pow(10.0, e));
    canvas.Line(left, y, right, y, grey);
    canvas.Text(left - 60, y - 5, Decade(e), black);
  }
  canvas.Line(left, bottom, right, bottom, black);
  canvas.Line(left, top, left, bottom, black);
  canvas.Text((left + right) / 2 - 4 * 2 * static_cast<int>(xLabel.size()) / 2, bottom + 35, xLabel, black);
  canvas.Text(10, 8, yLabel, black);
  int legend = top + 10;
  for (const auto & s : series)
  {
    std::vector<std::pair<int, int>> pts;
    for (const auto & p : s.Points)
      if (p[0] > 0 && p[1] > 0 && std::isfinite(p[0]) && std::isfinite(p[1]))
        pts.emplace_back(px(p[0]), py(p[1]));
    if (s.Line)
      for (std::size_t i = 1; i < pts.size(); ++i)
        canvas.Line(pts[i - 1].first, pts[i - 1].second, pts[i].first, pts[i].second, s.Color, 2);
    else
      for (const auto & p : pts)
        canvas.Marker(p.first, p.second, s.Color, s.Hollow);
    if (!s.Label.empty())
    {
      if (s.Line)
        canvas.Line(right - 230, legend + 4, right - 210, legend + 4, s.Color, 2);
      else
        canvas.Marker(right - 220, legend + 4, s.Color, s.Hollow);
      canvas.Text(right - 200, legend, s.Label, black);
      legend += 18;
    }
  }
  return image;
}

} // namespace depvr
