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
 * Inputs: the reference intermediate image (SetReferenceImage, input 0) and the dependent one
 * (SetDependentImage, input 1), premultiplied linear RGBA on the same grid. Output: the fused RGB
 * picture on that grid (GetOutput()). Parameter: Background (linear RGB, default black).
 * \ingroup depvrFusion
 * \sa HSVFusionImageFilter, WeightedFusionImageFilter, PerceptualFusionImageFilter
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

  /** A linear RGB colour, components in [0,1]. */
  using ColorType = std::array<double, 3>;
  /** An input pixel: premultiplied linear RGBA (float). */
  using InputPixelType = RGBAImageType::PixelType;
  /** An output pixel: RGB (float). */
  using OutputPixelType = RGBImageType::PixelType;

  /** The reference volume's intermediate image (input 0). */
  void
  SetReferenceImage(const RGBAImageType * image);
  /** The dependent volume's intermediate image (input 1), on the reference image's grid. */
  void
  SetDependentImage(const RGBAImageType * image);

  /** Linear RGB behind the pictures (default black). */
  void
  SetBackground(const ColorType & background)
  {
    m_Background = background;
    this->Modified();
  }
  /** Linear RGB behind the pictures. */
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

  /** Fuses the rows of `region` with FuseRow, over the background. */
  void
  DynamicThreadedGenerateData(const OutputImageRegionType & region) override;

private:
  ColorType m_Background{ { 0.0, 0.0, 0.0 } };
};

} // namespace depvr

#endif
