#ifndef depvrPictures_h
#define depvrPictures_h

#include "depvrImageTypes.h"
#include <array>

namespace depvr
{
/** Premultiplied RGBA over an opaque background: C + (1 - A) * background, linear RGB. */
RGBImageType::Pointer
CompositeOverBackground(const RGBAImageType * image, const std::array<double, 3> & background);

/** Linear [0,1] -> 0..255 by rounding, clamped; no gamma (DESIGN.md 2). */
PictureType::Pointer
ToPicture(const RGBImageType * image);

/** The 8-bit value of a linear component in [0,1]. */
inline unsigned char
ToByte(double x)
{
  x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
  return static_cast<unsigned char>(x * 255.0 + 0.5);
}

} // namespace depvr

#endif
