#include "depvrFusionImageFilter.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

namespace depvr
{
FusionImageFilter::FusionImageFilter()
{
  this->SetNumberOfRequiredInputs(2);
  this->DynamicMultiThreadingOn();
}

void
FusionImageFilter::SetReferenceImage(const RGBAImageType * image)
{
  this->SetNthInput(0, const_cast<RGBAImageType *>(image));
}

void
FusionImageFilter::SetDependentImage(const RGBAImageType * image)
{
  this->SetNthInput(1, const_cast<RGBAImageType *>(image));
}

void
FusionImageFilter::DynamicThreadedGenerateData(const OutputImageRegionType & region)
{
  itk::ImageRegionConstIterator<RGBAImageType> ref(this->GetInput(0), region);
  itk::ImageRegionConstIterator<RGBAImageType> dep(this->GetInput(1), region);
  itk::ImageRegionIterator<RGBImageType> out(this->GetOutput(), region);
  for (; !out.IsAtEnd(); ++ref, ++dep, ++out)
  {
    out.Set(this->FusePixel(ref.Get(), dep.Get()));
  }
}

} // namespace depvr
