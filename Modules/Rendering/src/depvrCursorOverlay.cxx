#include "depvrCursorOverlay.h"

#include <cmath>
#include <vector>

namespace depvr
{
CursorPixels
DrawCursor(RGBImageType * picture, const CameraFrame & frame, const PointImageType * termination,
           const std::array<double, 3> & point, const CursorStyle & style)
{
  const long width = static_cast<long>(frame.Width), height = static_cast<long>(frame.Height);
  const double ps = frame.PixelSpacing;
  // 0 untouched, 1 hidden, 2 visible.
  std::vector<unsigned char> mask(static_cast<std::size_t>(width * height), 0);
  const double half = std::max(0.0, style.HalfLengthMm);
  const double ds = 0.5 * ps;
  // Only the part of each line within the picture's diagonal of its centre can land in it (the
  // projection does not lengthen distances): a line of 1e9 mm costs what one across the picture
  // does, instead of 4e9 steps.
  const double diagonal = ps * std::hypot(static_cast<double>(width), static_cast<double>(height));
  const itk::Vector<float, 3> * term = termination->GetBufferPointer();
  for (int axis = 0; axis < 3; ++axis)
  {
    const double nearest = frame.Center[axis] - point[axis]; // s of the line's point nearest the centre
    const double lo = std::max(-half, nearest - diagonal), hi = std::min(half, nearest + diagonal);
    if (!(lo <= hi))
    {
      continue;
    }
    const double first = std::floor(lo / ds);
    const long steps = static_cast<long>(std::ceil((hi - lo) / ds)) + 2;
    for (long j = 0; j < steps; ++j)
    {
      const double s = std::max(-half, std::min(half, (first + static_cast<double>(j)) * ds));
      double q[3] = { point[0], point[1], point[2] };
      q[axis] += s;
      double u = 0.0, v = 0.0, depth = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        const double d = q[k] - frame.Center[k];
        u += d * frame.Right[k];
        v += d * frame.Up[k];
        depth += q[k] * frame.Direction[k];
      }
      // Inverse of CameraFrame::RayOrigin.
      const long column = std::lround(u / ps + 0.5 * width - 0.5);
      const long row = std::lround(0.5 * height - 0.5 - v / ps);
      if (column < 0 || column >= width || row < 0 || row >= height)
      {
        continue;
      }
      const long at = row * width + column;
      const auto & t = term[at];
      bool visible = true;
      if (std::isfinite(t[0]))
      {
        const double wall = t[0] * frame.Direction[0] + t[1] * frame.Direction[1] + t[2] * frame.Direction[2];
        visible = depth <= wall;
      }
      if (visible)
      {
        mask[at] = 2;
      }
      else if (mask[at] == 0)
      {
        // Dashes along the line's projected length in pixels.
        const double along = std::abs(s) / ps * std::hypot(frame.Right[axis], frame.Up[axis]);
        const bool on = style.DashPixels <= 0.0 ||
                        static_cast<long>(std::floor(along / style.DashPixels)) % 2 == 0;
        if (on)
        {
          mask[at] = 1;
        }
      }
    }
  }
  CursorPixels counts;
  itk::RGBPixel<float> * p = picture->GetBufferPointer();
  for (long at = 0; at < width * height; ++at)
  {
    if (mask[at] == 0)
    {
      continue;
    }
    const double w = mask[at] == 2 ? 1.0 : style.HiddenOpacity;
    for (int k = 0; k < 3; ++k)
    {
      p[at][k] = static_cast<float>((1.0 - w) * p[at][k] + w * style.Color[k]);
    }
    ++(mask[at] == 2 ? counts.Visible : counts.Hidden);
  }
  return counts;
}

} // namespace depvr
