#include "depvrSlicePanel.h"

#include "depvrBitmapFont.h"
#include "depvrError.h"
#include "depvrFusionColorMap.h"
#include "depvrPictures.h"
#include "depvrVolumeStatistics.h"
#include <cmath>
#include <cstdio>
#include <sstream>

namespace depvr
{
namespace
{
constexpr int kGap = 8;             // pixels between slices
constexpr int kCursorGap = 4;       // the slice lines stop this many pixels from the cursor
constexpr int kBarWidth = 16;
constexpr int kLabelScale = 2;
const std::array<unsigned char, 3> kLineColor{ { 255, 220, 0 } };
const std::array<unsigned char, 3> kTextColor{ { 255, 255, 255 } };

std::vector<double>
DefaultWindow(const VolumeType * image, const std::vector<double> & given)
{
  if (!given.empty())
    return given;
  const auto p = NonZeroPercentiles(image, { 1.0, 99.0 });
  const auto range = DefaultRampRange(image, p[0], p[1], 1.0);
  return { range[0], range[1] };
}

std::string
Number(double x)
{
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", x);
  return buffer;
}

PictureType::Pointer
Blank(unsigned int width, unsigned int height)
{
  auto image = PictureType::New();
  PictureType::RegionType region;
  region.SetSize({ { width, height } });
  image->SetRegions(region);
  image->Allocate();
  image->FillBuffer(itk::RGBPixel<unsigned char>(static_cast<unsigned char>(0)));
  return image;
}

void
Paste(PictureType * canvas, const PictureType * image, int x0, int y0)
{
  const auto cs = canvas->GetBufferedRegion().GetSize();
  const auto is = image->GetBufferedRegion().GetSize();
  for (unsigned int y = 0; y < is[1]; ++y)
    for (unsigned int x = 0; x < is[0]; ++x)
    {
      const long cx = x0 + static_cast<long>(x), cy = y0 + static_cast<long>(y);
      if (cx >= 0 && cy >= 0 && cx < static_cast<long>(cs[0]) && cy < static_cast<long>(cs[1]))
        canvas->GetBufferPointer()[cy * cs[0] + cx] = image->GetBufferPointer()[y * is[0] + x];
    }
}

/** One annotated slice picture. */
PictureType::Pointer
AnnotatedSlice(const VolumeType * reference, const VolumeType * dependent,
               const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SliceGeometry & g,
               double saturation, FusionColorMapEnums::ColorMap map)
{
  PictureType::Pointer picture = ToPicture(FusedSlice(reference, dependent, transform, g, saturation, map));
  const long w = g.Width, h = g.Height;
  auto * p = picture->GetBufferPointer();
  auto set = [&](long x, long y) {
    if (x >= 0 && y >= 0 && x < w && y < h)
    {
      for (int k = 0; k < 3; ++k)
        p[y * w + x][k] = kLineColor[k];
    }
  };
  // The lines of the other two slices, broken around the cursor.
  for (long x = 0; x < w; ++x)
    if (std::abs(x - g.CursorColumn) > kCursorGap)
      set(x, g.CursorRow);
  for (long y = 0; y < h; ++y)
    if (std::abs(y - g.CursorRow) > kCursorGap)
      set(g.CursorColumn, y);
  const auto labels = g.EdgeLabels();
  const int glyph = 5 * kLabelScale;
  auto text = [&](int x, int y, char c) { DrawText(picture, x, y, std::string(1, c), kTextColor, kLabelScale); };
  text(2, static_cast<int>(h / 2) - glyph / 2, labels[0]);
  text(static_cast<int>(w) - 2 - TextWidth("x", kLabelScale), static_cast<int>(h / 2) - glyph / 2, labels[1]);
  text(static_cast<int>(w / 2) - TextWidth("x", kLabelScale) / 2, 2, labels[2]);
  text(static_cast<int>(w / 2) - TextWidth("x", kLabelScale) / 2, static_cast<int>(h) - 2 - glyph, labels[3]);
  DrawText(picture, 2, 2, ToString(g.Orientation), kTextColor, 1);
  return picture;
}
} // namespace

PictureType::Pointer
SideBySide(const PictureType * left, const PictureType * right, unsigned int gap)
{
  const auto a = left->GetBufferedRegion().GetSize();
  const auto b = right->GetBufferedRegion().GetSize();
  auto canvas = Blank(static_cast<unsigned int>(a[0] + gap + b[0]), static_cast<unsigned int>(std::max(a[1], b[1])));
  Paste(canvas, left, 0, 0);
  Paste(canvas, right, static_cast<int>(a[0] + gap), 0);
  return canvas;
}

PictureType::Pointer
SlicePanel(const VolumeType * reference, const VolumeType * dependent,
           const itk::MatrixOffsetTransformBase<double, 3, 3> * transform, const SlicePanelOptions & options,
           nlohmann::json & info)
{
  const auto refWindow = DefaultWindow(reference, options.ReferenceWindow);
  const auto depWindow = DefaultWindow(dependent, options.DependentWindow);
  const VolumeType::Pointer ref = ApplyWindowLevel(reference, refWindow[0], refWindow[1], options.ReferenceMode);
  const VolumeType::Pointer dep = ApplyWindowLevel(dependent, depWindow[0], depWindow[1], options.DependentMode);
  double spacing = options.Spacing;
  if (!(spacing > 0.0))
  {
    const auto s = reference->GetSpacing();
    spacing = std::min(s[0], std::min(s[1], s[2]));
  }
  const auto box = DomainBox(reference);
  {
    // The same bound as render's --size: beyond it the panel needs gigabytes.
    const double extent = std::max(box[1] - box[0], std::max(box[3] - box[2], box[5] - box[4]));
    if (!(extent / spacing <= 16384.0))
    {
      std::ostringstream msg;
      msg << spacing << " mm gives slices of " << std::ceil(extent / spacing) << " pixels, above 16384";
      throw UserError("--spacing", msg.str());
    }
  }
  std::vector<PictureType::Pointer> pictures;
  unsigned int width = 0, height = 0;
  info["ref_window"] = refWindow;
  info["dep_window"] = depWindow;
  info["display"] = options.Radiological ? "radiological" : "neurological";
  info["spacing_mm"] = spacing;
  info["cursor_lps_mm"] = options.Cursor;
  for (SliceOrientation o : { SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal })
  {
    const SliceGeometry g = MakeSliceGeometry(o, box, options.Cursor, spacing, options.Radiological);
    pictures.push_back(AnnotatedSlice(ref, dep, transform, g, options.Saturation, options.ColorMap));
    const auto labels = g.EdgeLabels();
    info["slices"][ToString(o)] = { { "width", g.Width },
                                    { "height", g.Height },
                                    { "cursor_pixel", { g.CursorColumn, g.CursorRow } },
                                    { "left_right_top_bottom", std::string(labels.begin(), labels.end()) } };
    width += g.Width + kGap;
    height = std::max(height, g.Height);
  }
  const std::string hi = Number(depWindow[1]), lo = Number(depWindow[0]);
  const int numbers = std::max(TextWidth(hi, 1), TextWidth(lo, 1));
  auto canvas = Blank(width + kBarWidth + 4 + static_cast<unsigned int>(numbers) + 2, height);
  int x = 0;
  for (const auto & picture : pictures)
  {
    Paste(canvas, picture, x, 0);
    x += static_cast<int>(picture->GetBufferedRegion().GetSize(0)) + kGap;
  }
  // The colour bar: the dependent grey level 1 at the top to 0 at the bottom, in the slices' map,
  // at full value for HSV and at the perceptual map's most colourful lightness.
  const double barGrey = ColorBarReferenceGrey(options.ColorMap);
  const auto cs = canvas->GetBufferedRegion().GetSize();
  for (unsigned int y = 0; y < height; ++y)
  {
    const double grey = height > 1 ? 1.0 - static_cast<double>(y) / (height - 1) : 1.0;
    const auto c = FusionColor(options.ColorMap, barGrey, grey, true, options.Saturation);
    for (int k = 0; k < kBarWidth; ++k)
    {
      auto & p = canvas->GetBufferPointer()[y * cs[0] + x + k];
      for (int i = 0; i < 3; ++i)
        p[i] = ToByte(c[i]);
    }
  }
  DrawText(canvas, x + kBarWidth + 4, 0, hi, kTextColor, 1);
  DrawText(canvas, x + kBarWidth + 4, static_cast<int>(height) - 5, lo, kTextColor, 1);
  info["colour_bar"] = { { "top", depWindow[1] }, { "bottom", depWindow[0] } };
  // Only when not the default, so that the sidecars of HSV panels stay as they were.
  if (options.ColorMap != FusionColorMapEnums::ColorMap::HSV)
    info["fusion"] = ToString(options.ColorMap);
  return canvas;
}

} // namespace depvr
