#ifndef depvrGradientWeightingImageFilter_h
#define depvrGradientWeightingImageFilter_h

#include "depvrImageTypes.h"
#include "itkImageToImageFilter.h"

namespace depvr
{
/** \class GradientWeightingImageFilter
 * \brief Gradient-weighted anatomy (thesis 5.2.4): emphasises surfaces such as the ventricles.
 *
 * out = (1 - w) * N(value) + w * N(|grad (G_sigma * reference)|), where N(x) = (x - min) / (max - min)
 * over the finite voxels of x (0 where max = min), G_sigma a Gaussian of SigmaMm mm (recursive
 * Gaussian derivatives, ITK's GradientMagnitudeRecursiveGaussianImageFilter; central differences
 * in mm when SigmaMm = 0 or an axis has fewer than 4 voxels) and w = Weight in [0, 1]. value is the reference, or the optional
 * ValueImage (e.g. the windowed reference, already in [0, 1], taken as is): the thesis computes
 * the gradient before the window removes white matter. The output lies in [0, 1], on the
 * reference's grid. Float 3D.
 *
 * Inputs: SetReferenceImage (input 0, required), SetValueImage (input 1, optional). Output: the
 * weighted volume (GetOutput()). Parameters: Weight (default 0.5), SigmaMm (default 1 mm).
 * \code
 * auto weighting = depvr::GradientWeightingImageFilter::New();
 * weighting->SetReferenceImage(mri);
 * weighting->SetWeight(0.5);
 * weighting->Update();
 * \endcode
 * \ingroup depvrPreprocessing
 * \sa WindowLevelImageFilter
 */
class GradientWeightingImageFilter : public itk::ImageToImageFilter<VolumeType, VolumeType>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(GradientWeightingImageFilter);
  using Self = GradientWeightingImageFilter;
  using Superclass = itk::ImageToImageFilter<VolumeType, VolumeType>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(GradientWeightingImageFilter, itk::ImageToImageFilter);

  /** Default Gaussian scale of the gradient, mm. */
  static constexpr double kSigmaDefaultMm = 1.0;

  /** The reference whose gradient is taken (input 0). */
  void
  SetReferenceImage(const VolumeType * image)
  {
    this->SetNthInput(0, const_cast<VolumeType *>(image));
  }
  /** Optional: the value term, on the reference's grid, used as is instead of N(reference). */
  void
  SetValueImage(const VolumeType * image)
  {
    this->SetNthInput(1, const_cast<VolumeType *>(image));
  }

  /** w, the gradient term's share in [0, 1] (clamped; default 0.5; `--gradient-weight`). */
  itkSetClampMacro(Weight, double, 0.0, 1.0);
  /** w. */
  itkGetConstMacro(Weight, double);
  /** The Gaussian's sigma in mm (default kSigmaDefaultMm; 0: central differences). */
  itkSetMacro(SigmaMm, double);
  /** The Gaussian's sigma in mm. */
  itkGetConstMacro(SigmaMm, double);

  /** N(x) bounds found in the last update (for the sidecar and tests). */
  itkGetConstMacro(GradientMaximum, double);

protected:
  GradientWeightingImageFilter();
  ~GradientWeightingImageFilter() override = default;
  /** The whole inputs: the gradient and the normalisation see every voxel. */
  void
  GenerateInputRequestedRegion() override;
  /** Gradient magnitude, the two normalisations and their mix. */
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_Weight{ 0.5 };
  double m_SigmaMm{ kSigmaDefaultMm };
  double m_GradientMaximum{ 0.0 };
};

} // namespace depvr

#endif
