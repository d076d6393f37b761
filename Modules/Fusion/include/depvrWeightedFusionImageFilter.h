#ifndef depvrWeightedFusionImageFilter_h
#define depvrWeightedFusionImageFilter_h

#include "depvrImageTypes.h"
#include "itkImageToImageFilter.h"
#include <array>

namespace depvr
{
/** \class WeightedFusionImageFilter
 * \brief Blends the two intermediate images with user weights (thesis 4.3):
 * out = clamp(wr * (reference over background) + wd * (dependent over background), 0, 1).
 *
 * \sa HSVFusionImageFilter, DependentRenderingImageFilter
 */
class WeightedFusionImageFilter : public itk::ImageToImageFilter<RGBAImageType, RGBImageType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WeightedFusionImageFilter);
  using Self = WeightedFusionImageFilter;
  using Superclass = itk::ImageToImageFilter<RGBAImageType, RGBImageType>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(WeightedFusionImageFilter, itk::ImageToImageFilter);

  using ColorType = std::array<double, 3>;

  void
  SetReferenceImage(const RGBAImageType * image);
  void
  SetDependentImage(const RGBAImageType * image);
  /** Weight of the reference picture (default 0.5, >= 0). */
  itkSetMacro(ReferenceWeight, double);
  itkGetConstMacro(ReferenceWeight, double);
  /** Weight of the dependent picture (default 0.5, >= 0). */
  itkSetMacro(DependentWeight, double);
  itkGetConstMacro(DependentWeight, double);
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
  WeightedFusionImageFilter();
  ~WeightedFusionImageFilter() override = default;
  void
  DynamicThreadedGenerateData(const OutputImageRegionType & region) override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_ReferenceWeight{ 0.5 };
  double m_DependentWeight{ 0.5 };
  ColorType m_Background{ { 0.0, 0.0, 0.0 } };
};

} // namespace depvr

#endif
