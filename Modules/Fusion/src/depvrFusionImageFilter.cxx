#include "depvrFusionImageFilter.h"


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
  // Row by row through pointers: three region iterators cost more than a fused pixel.
  const RGBAImageType * reference = this->GetInput(0);
  const RGBAImageType * dependent = this->GetInput(1);
  RGBImageType * output = this->GetOutput();
  const itk::SizeValueType width = region.GetSize(0);
  for (itk::SizeValueType y = 0; y < region.GetSize(1); ++y)
  {
    OutputImageRegionType::IndexType start = region.GetIndex();
    start[1] += static_cast<itk::IndexValueType>(y);
    const InputPixelType * r = reference->GetBufferPointer() + reference->ComputeOffset(start);
    const InputPixelType * d = dependent->GetBufferPointer() + dependent->ComputeOffset(start);
    OutputPixelType * o = output->GetBufferPointer() + output->ComputeOffset(start);
    this->FuseRow(r, d, o, width);
  }
}

} // namespace depvr
