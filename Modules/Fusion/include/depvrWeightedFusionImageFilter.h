#ifndef depvrWeightedFusionImageFilter_h
#define depvrWeightedFusionImageFilter_h

#include "depvrFusionImageFilter.h"
#include <array>

namespace depvr
{
/** \class WeightedFusionImageFilter
 * \brief Blends the two intermediate images with user weights (thesis 4.3), premultiplied,
 * and composites the blend over the background once:
 * out = clamp(wr * reference + wd * dependent + max(0, 1 - wr * A_ref - wd * A_dep) * background, 0, 1).
 * For wr + wd = 1 this is wr * (reference over background) + wd * (dependent over background);
 * where neither image shows anything it is the background for any weights, and weights summing
 * below 1 make the blend translucent over the background.
 *
 * Inputs: SetReferenceImage, SetDependentImage (FusionImageFilter). Output: linear RGB in [0,1].
 * Parameters: ReferenceWeight, DependentWeight (>= 0, default 0.5 each), Background (default black).
 * \code
 * auto fusion = depvr::WeightedFusionImageFilter::New();
 * fusion->SetReferenceImage(renderer->GetReferenceOutput());
 * fusion->SetDependentImage(renderer->GetDependentOutput());
 * fusion->SetReferenceWeight(0.7);
 * fusion->SetDependentWeight(0.3);
 * fusion->Update();
 * \endcode
 * \ingroup depvrFusion
 * \sa HSVFusionImageFilter, DependentRenderingImageFilter
 */
class WeightedFusionImageFilter : public FusionImageFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(WeightedFusionImageFilter);
  using Self = WeightedFusionImageFilter;
  using Superclass = FusionImageFilter;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(WeightedFusionImageFilter, FusionImageFilter);

  /** Weight of the reference picture (default 0.5, >= 0). */
  itkSetMacro(ReferenceWeight, double);
  /** Weight of the reference picture. */
  itkGetConstMacro(ReferenceWeight, double);
  /** Weight of the dependent picture (default 0.5, >= 0). */
  itkSetMacro(DependentWeight, double);
  /** Weight of the dependent picture. */
  itkGetConstMacro(DependentWeight, double);

protected:
  WeightedFusionImageFilter() = default;
  ~WeightedFusionImageFilter() override = default;
  void
  FuseRow(const InputPixelType * reference, const InputPixelType * dependent, OutputPixelType * output,
          itk::SizeValueType n) const override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_ReferenceWeight{ 0.5 };
  double m_DependentWeight{ 0.5 };
};

} // namespace depvr

#endif
