#include "depvrOrthoSlice.h"

#include "itkLinearInterpolateImageFunction.h"
#include <cmath>
#include <limits>

namespace depvr
{
std::string
ToString(SliceOrientation orientation)
{
  switch (orientation)
  {
    case SliceOrientation::Axial:
      return "axial";
    case SliceOrientation::Coronal:
      return "coronal";
    case SliceOrientation::Sagittal:
      return "sagittal";
  }
  return "unknown";
}

std::array<char, 4>
SliceGeometry::EdgeLabels() const
{
  // Letter of the positive and negative LPS direction of each axis.
  const char positive[3] = { 'L', 'P', 'S' };
  const char negative[3] = { 'R', 'A', 'I' };
  auto label = [&](int axis, double sign) { return sign > 0 ? positive[axis] : negative[axis]; };
  // Left edge: towards decreasing columns; top edge: towards decreasing rows.
  return { { label(HorizontalAxis, -HorizontalSign), label(HorizontalAxis, HorizontalSign),
             label(VerticalAxis, -VerticalSign), label(VerticalAxis, VerticalSign) } };
}

SliceGeometry
MakeSliceGeometry(SliceOrientation orientation, const std::array<double, 6> & box, const std::array<double, 3> & cursor,
                  double spacing, bool radiological)
{
  SliceGeometry g;
  g.Orientation = orientation;
  g.Cursor = cursor;
  g.Spacing = spacing > 0.0 ? spacing : 1.0;
  // Radiological: +x (patient's left) towards the screen's right.
  const double xSign = radiological ? 1.0 : -1.0;
  switch (orientation)
  {
    case SliceOrientation::Axial:
      g.HorizontalAxis = 0, g.VerticalAxis = 1, g.NormalAxis = 2;
      g.HorizontalSign = xSign, g.VerticalSign = 1.0; // anterior (-y) at the top
      break;
    case SliceOrientation::Coronal:
      g.HorizontalAxis = 0, g.VerticalAxis = 2, g.NormalAxis = 1;
      g.HorizontalSign = xSign, g.VerticalSign = -1.0; // superior (+z) at the top
      break;
    case SliceOrientation::Sagittal:
      g.HorizontalAxis = 1, g.VerticalAxis = 2, g.NormalAxis = 0;
      g.HorizontalSign = 1.0, g.VerticalSign = -1.0; // anterior on the left
      break;
  }
  // Pixels from the box's low to high face along each screen axis, through the cursor.
  auto extent = [&](int axis, double sign, unsigned int & n, long & cursorIndex) {
    const double lo = box[2 * axis], hi = box[2 * axis + 1];
    // Offsets m (in pixels, along the screen direction) of pixel centres inside [lo, hi].
    const double a = sign > 0 ? (lo - cursor[axis]) / g.Spacing : (cursor[axis] - hi) / g.Spacing;
    const double b = sign > 0 ? (hi - cursor[axis]) / g.Spacing : (cursor[axis] - lo) / g.Spacing;
    const long first = static_cast<long>(std::ceil(a - 1e-9));
    const long last = static_cast<long>(std::floor(b + 1e-9));
    n = last >= first ? static_cast<unsigned int>(last - first + 1) : 1u;
    cursorIndex = -first;
  };
  extent(g.HorizontalAxis, g.HorizontalSign, g.Width, g.CursorColumn);
  extent(g.VerticalAxis, g.VerticalSign, g.Height, g.CursorRow);
  return g;
}

std::array<double, 6>
DomainBox(const VolumeType * image)
{
  std::array<double, 6> box{ { HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL } };
  const auto region = image->GetLargestPossibleRegion();
  for (unsigned int c = 0; c < 8; ++c)
  {
    itk::ContinuousIndex<double, 3> index;
    for (unsigned int a = 0; a < 3; ++a)
    {
      const double first = static_cast<double>(region.GetIndex(a));
      index[a] = (c >> a) & 1u ? first + static_cast<double>(region.GetSize(a)) - 1.0 : first;
    }
    VolumeType::PointType p;
    image->TransformContinuousIndexToPhysicalPoint(index, p);
    for (int a = 0; a < 3; ++a)
    {
      box[2 * a] = std::min(box[2 * a], p[a]);
      box[2 * a + 1] = std::max(box[2 * a + 1], p[a]);
    }
  }
  return box;
}

namespace
{
using InterpolatorType = itk::LinearInterpolateImageFunction<VolumeType, double>;

double
Sample(const VolumeType * image, const InterpolatorType * interpolator, const std::array<double, 3> & point)
{
  VolumeType::PointType p;
  for (int a = 0; a < 3; ++a)
    p[a] = point[a];
  itk::ContinuousIndex<double, 3> index;
  image->TransformPhysicalPointToContinuousIndex(p, index);
  const auto region = image->GetLargestPossibleRegion();
  constexpr double tolerance = 1e-6;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = static_cast<double>(region.GetIndex(a));
    const double hi = lo + static_cast<double>(region.GetSize(a)) - 1.0;
    if (index[a] < lo - tolerance || index[a] > hi + tolerance)
      return std::numeric_limits<double>::quiet_NaN();
    index[a] = std::min(hi, std::max(lo, index[a]));
  }
  return interpolator->EvaluateAtContinuousIndex(index);
}
} // namespace

double
SampleVolume(const VolumeType * image, const std::array<double, 3> & point)
{
  auto interpolator = InterpolatorType::New();
  interpolator->SetInputImage(image);
  return Sample(image, interpolator, point);
}

RGBImageType::Pointer
FusedSlice(const VolumeType * reference, const VolumeType * dependent,
           const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SliceGeometry & geometry,
           double saturation, FusionColorMapEnums::ColorMap map)
{
  auto out = RGBImageType::New();
  RGBImageType::RegionType region;
  region.SetSize({ { geometry.Width, geometry.Height } });
  out->SetRegions(region);
  out->Allocate();
  auto refInterpolator = InterpolatorType::New();
  refInterpolator->SetInputImage(reference);
  auto depInterpolator = InterpolatorType::New();
  depInterpolator->SetInputImage(dependent);
  itk::RGBPixel<float> * buffer = out->GetBufferPointer();
  for (long row = 0; row < static_cast<long>(geometry.Height); ++row)
  {
    for (long column = 0; column < static_cast<long>(geometry.Width); ++column)
    {
      const std::array<double, 3> p = geometry.Point(column, row);
      const double v = Sample(reference, refInterpolator, p);
      std::array<double, 3> q = p;
      if (transform)
      {
        itk::Point<double, 3> tp;
        for (int a = 0; a < 3; ++a)
          tp[a] = p[a];
        const auto t = transform->TransformPoint(tp);
        for (int a = 0; a < 3; ++a)
          q[a] = t[a];
      }
      const double g = Sample(dependent, depInterpolator, q);
      const bool defined = std::isfinite(g) && g > 0.0;
      const auto c = FusionColor(map, std::isfinite(v) ? v : 0.0, defined ? g : 0.0, defined, saturation);
      auto & o = buffer[row * static_cast<long>(geometry.Width) + column];
      for (int k = 0; k < 3; ++k)
        o[k] = static_cast<float>(c[k]);
    }
  }
  return out;
}

} // namespace depvr
