#ifndef depvrImageTypes_h
#define depvrImageTypes_h

#include "itkImage.h"
#include "itkRGBAPixel.h"
#include "itkRGBPixel.h"
#include "itkVector.h"

namespace depvr
{
/** One pixel type per role (float), so each ITK template is instantiated once. */
using VolumeType = itk::Image<float, 3>;
/** Premultiplied linear RGBA intermediate image, components in [0,1]. */
using RGBAImageType = itk::Image<itk::RGBAPixel<float>, 2>;
/** Linear RGB picture, components in [0,1]. */
using RGBImageType = itk::Image<itk::RGBPixel<float>, 2>;
/** 8-bit picture as written to PNG. */
using PictureType = itk::Image<itk::RGBPixel<unsigned char>, 2>;
/** Scalar float map (termination depth, in mm; NaN where none). */
using FloatImageType = itk::Image<float, 2>;
/** Termination points, LPS mm; NaN where none. */
using PointImageType = itk::Image<itk::Vector<float, 3>, 2>;

/** Rec. 709 luminance of linear RGB: the "grey level" of a picture. */
inline double
Luminance(double r, double g, double b)
{
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

} // namespace depvr

#endif
