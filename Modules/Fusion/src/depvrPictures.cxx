#include "depvrPictures.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

namespace depvr
{
RGBImageType::Pointer
CompositeOverBackground(const RGBAImageType * image, const std::array<double, 3> & background)
{
  auto out = RGBImageType::New();
  out->CopyInformation(image);
  out->SetRegions(image->GetBufferedRegion());
  out->Allocate();
  itk::ImageRegionConstIterator<RGBAImageType> in(image, image->GetBufferedRegion());
  itk::ImageRegionIterator<RGBImageType> it(out, out->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++in, ++it)
  {
    const auto & p = in.Get();
    RGBImageType::PixelType q;
    for (int k = 0; k < 3; ++k)
    {
      q[k] = static_cast<float>(p[k] + (1.0 - p[3]) * background[k]);
    }
    it.Set(q);
  }
  return out;
}

PictureType::Pointer
ToPicture(const RGBImageType * image)
{
  auto out = PictureType::New();
  out->CopyInformation(image);
  out->SetRegions(image->GetBufferedRegion());
  out->Allocate();
  itk::ImageRegionConstIterator<RGBImageType> in(image, image->GetBufferedRegion());
  itk::ImageRegionIterator<PictureType> it(out, out->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++in, ++it)
  {
    const auto & p = in.Get();
    PictureType::PixelType q;
    for (int k = 0; k < 3; ++k)
    {
      q[k] = ToByte(p[k]);
    }
    it.Set(q);
  }
  return out;
}

} // namespace depvr
