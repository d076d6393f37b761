#ifndef depvrHSVFusionImageFilter_h
#define depvrHSVFusionImageFilter_h

#include "depvrFusionImageFilter.h"
#include <array>

namespace depvr
{
/** \brief The fusion colour table (thesis 5.2.3, DESIGN.md 2) for one pixel: V = value (reference
 * grey level), H = 240 deg x (1 - dependent grey level) (blue low, green middle, red high),
 * S = saturation where the dependent is defined, else 0. Inputs are clamped to [0,1]; the
 * result is linear RGB in [0,1]. Shared by the 3D and the 2D fused views.
 * \ingroup depvrFusion */
std::array<double, 3>
HSVFusionColor(double value, double dependentGrey, bool dependentDefined, double saturation);

/** \brief Standard HSV -> RGB, hue in degrees (any real), s and v in [0,1].
 * \ingroup depvrFusion */
std::array<double, 3>
HSVToRGB(double hueDegrees, double saturation, double value);

/** \class HSVFusionImageFilter
 * \brief Fuses the reference and dependent intermediate images by the 2D fusion colour table.
 *
 * V is the luminance of the reference image composited over the background; the dependent grey
 * level is the luminance of the (premultiplied) dependent image over black, so a ray that met
 * little of the dependent reads as low; the dependent is defined where its opacity is > 0.
 * Inputs are premultiplied linear RGBA, the output linear RGB.
 *
 * Inputs: SetReferenceImage, SetDependentImage (FusionImageFilter). Output: linear RGB in [0,1].
 * Parameters: Saturation (0 to 1, default 1), Background (linear RGB, default black).
 * \code
 * auto fusion = depvr::HSVFusionImageFilter::New();
 * fusion->SetReferenceImage(renderer->GetReferenceOutput());
 * fusion->SetDependentImage(renderer->GetDependentOutput());
 * fusion->SetSaturation(0.8);
 * fusion->Update();
 * \endcode
 * \ingroup depvrFusion
 * \sa HSVFusionColor, WeightedFusionImageFilter, DependentRenderingImageFilter
 */
class HSVFusionImageFilter : public FusionImageFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(HSVFusionImageFilter);
  using Self = HSVFusionImageFilter;
  using Superclass = FusionImageFilter;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(HSVFusionImageFilter, FusionImageFilter);

  /** HSV saturation where the dependent is defined, in [0,1] (default 1). */
  itkSetClampMacro(Saturation, double, 0.0, 1.0);
  /** HSV saturation where the dependent is defined, in [0,1]. */
  itkGetConstMacro(Saturation, double);

protected:
  HSVFusionImageFilter() = default;
  ~HSVFusionImageFilter() override = default;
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
