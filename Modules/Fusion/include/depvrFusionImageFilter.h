#ifndef depvrFusionImageFilter_h
#define depvrFusionImageFilter_h

#include "depvrImageTypes.h"
#include "itkImageToImageFilter.h"
#include <array>

namespace depvr
{
/** \class FusionImageFilter
 * \brief Base of the filters that fuse the reference and dependent intermediate images
 * (premultiplied linear RGBA, same grid) into one linear RGB picture, pixel by pixel: the named
 * inputs, the background and the threaded loop; subclasses say how one pixel is fused.
 *
 * \sa HSVFusionImageFilter, WeightedFusionImageFilter
 */
class FusionImageFilter : public itk::ImageToImageFilter<RGBAImageType, RGBImageType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(FusionImageFilter);
  using Self = FusionImageFilter;
  using Superclass = itk::ImageToImageFilter<RGBAImageType, RGBImageType>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkTypeMacro(FusionImageFilter, itk::ImageToImageFilter);

  using ColorType = std::array<double, 3>;
  using InputPixelType = RGBAImageType::PixelType;
  using OutputPixelType = RGBImageType::PixelType;

  void
  SetReferenceImage(const RGBAImageType * image);
  void
  SetDependentImage(const RGBAImageType * image);

  /** Linear RGB behind the pictures (default black). */
  void
  SetBackground(const ColorType & background)
  {
    m_Background = background;
    this->Modified();
  }
  const ColorType &
  GetBackground() const
  {
    return m_Background;
  }

protected:
  FusionImageFilter();
  ~FusionImageFilter() override = default;

  /** Output pixels [0, n) of a row from the reference and dependent pixels at the same places.
   * A row per call, not a pixel: a virtual call per pixel cost a fifth of an HSV pixel. */
  virtual void
  FuseRow(const InputPixelType * reference, const InputPixelType * dependent, OutputPixelType * output,
          itk::SizeValueType n) const = 0;

  void
  DynamicThreadedGenerateData(const OutputImageRegionType & region) override;

private:
  ColorType m_Background{ { 0.0, 0.0, 0.0 } };
};

} // namespace depvr

#endif
