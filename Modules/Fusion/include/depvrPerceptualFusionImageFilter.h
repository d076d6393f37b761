#ifndef depvrPerceptualFusionImageFilter_h
#define depvrPerceptualFusionImageFilter_h

#include "depvrFusionImageFilter.h"

namespace depvr
{
/** \class PerceptualFusionImageFilter
 * \brief Fuses the reference and dependent intermediate images by the perceptual fusion map:
 * lightness from the reference alone, the dependent as hue at that lightness.
 *
 * The inputs are read exactly as HSVFusionImageFilter reads them: the reference grey r is the
 * luminance of the reference image composited over the background, the dependent grey d the
 * luminance of the premultiplied dependent image over black, and the dependent is defined where
 * its opacity is > 0. Each pixel is PerceptualFusionColor(r, d, defined, saturation), clamped to
 * [0,1]. Unlike the other fusions the output holds sRGB-encoded values, not linear RGB: rounded
 * to 8 bits as every picture is, it is an sRGB picture with the map's CIELAB colours.
 *
 * Inputs: SetReferenceImage, SetDependentImage (FusionImageFilter). Output: sRGB-encoded RGB in
 * [0,1]. Parameters: Saturation (0 to 1, default 1), Background (linear RGB, default black).
 * \code
 * auto fusion = depvr::PerceptualFusionImageFilter::New();
 * fusion->SetReferenceImage(renderer->GetReferenceOutput());
 * fusion->SetDependentImage(renderer->GetDependentOutput());
 * fusion->Update();
 * \endcode
 * \ingroup depvrFusion
 * \sa PerceptualFusionColor, HSVFusionImageFilter, WeightedFusionImageFilter
 */
class PerceptualFusionImageFilter : public FusionImageFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PerceptualFusionImageFilter);
  using Self = PerceptualFusionImageFilter;
  using Superclass = FusionImageFilter;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(PerceptualFusionImageFilter, FusionImageFilter);

  /** The fraction of the map's chroma where the dependent is defined, in [0,1] (default 1), as
   * HSV fusion's saturation. */
  itkSetClampMacro(Saturation, double, 0.0, 1.0);
  /** The fraction of the map's chroma where the dependent is defined, in [0,1]. */
  itkGetConstMacro(Saturation, double);

protected:
  PerceptualFusionImageFilter() = default;
  ~PerceptualFusionImageFilter() override = default;
  /** Builds the map's tables before the threads start, so no work unit waits for the first. */
  void
  BeforeThreadedGenerateData() override;
  void
  FuseRow(const InputPixelType * reference, const InputPixelType * dependent, OutputPixelType * output,
          itk::SizeValueType n) const override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_Saturation{ 1.0 };
};

} // namespace depvr

#endif
