#include "depvrDependentRenderingImageFilter.h"

#include "depvrEmptySpaceFootprint.h"
#include "depvrEmptySpaceGrid.h"
#include "depvrRayKernel.h"
#include "depvrVolumeStatistics.h"
#include "itkMultiThreaderBase.h"
#include <chrono>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace depvr
{
std::string
ToString(DependentRenderingEnums::Mode mode)
{
  switch (mode)
  {
    case DependentRenderingEnums::Mode::Fused:
      return "fused";
    case DependentRenderingEnums::Mode::Reference:
      return "reference";
    case DependentRenderingEnums::Mode::Dependent:
      return "dependent";
    case DependentRenderingEnums::Mode::Independent:
      return "independent";
  }
  return "unknown";
}

std::string
ToString(DependentRenderingEnums::DepthLimit limit)
{
  return limit == DependentRenderingEnums::DepthLimit::SinglePass ? "single-pass" : "two-pass";
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::Mode mode)
{
  return os << ToString(mode);
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DepthLimit limit)
{
  return os << ToString(limit);
}

DependentRenderingEnums::Mode
ModeFromString(const std::string & name)
{
  for (auto m : { DependentRenderingEnums::Mode::Fused, DependentRenderingEnums::Mode::Reference,
                  DependentRenderingEnums::Mode::Dependent, DependentRenderingEnums::Mode::Independent })
  {
    if (ToString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument("unknown mode '" + name + "' (expected fused, reference, dependent or independent)");
}

std::string
ToString(DependentRenderingEnums::DependentCompositing compositing)
{
  switch (compositing)
  {
    case DependentRenderingEnums::DependentCompositing::Over:
      return "over";
    case DependentRenderingEnums::DependentCompositing::Intermix:
      return "intermix";
    case DependentRenderingEnums::DependentCompositing::Maximum:
      return "mip";
    case DependentRenderingEnums::DependentCompositing::Average:
      return "average";
  }
  return "unknown";
}

std::ostream &
operator<<(std::ostream & os, DependentRenderingEnums::DependentCompositing compositing)
{
  return os << ToString(compositing);
}

DependentRenderingEnums::DependentCompositing
DependentCompositingFromString(const std::string & name)
{
  using C = DependentRenderingEnums::DependentCompositing;
  for (auto m : { C::Over, C::Intermix, C::Maximum, C::Average })
  {
    if (ToString(m) == name)
    {
      return m;
    }
  }
  throw std::invalid_argument("unknown dependent compositing '" + name +
                              "' (expected over, intermix, mip or average)");
}

DependentRenderingEnums::DepthLimit
DepthLimitFromString(const std::string & name)
{
  if (name == "single-pass")
  {
    return DependentRenderingEnums::DepthLimit::SinglePass;
  }
  if (name == "two-pass")
  {
    return DependentRenderingEnums::DepthLimit::TwoPass;
  }
  throw std::invalid_argument("unknown depth-limit implementation '" + name + "' (expected single-pass or two-pass)");
}

DependentRenderingImageFilter::DependentRenderingImageFilter()
  : m_ClipBox{ { -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL } }
  , m_CutBox{ { 1, 0, 1, 0, 1, 0 } }
  , m_SearchDepth(HUGE_VAL)
{
  m_Size.Fill(512);
  this->SetPrimaryInputName("ReferenceImage");
  this->AddOptionalInputName("DependentImage", 1);
  this->SetNumberOfRequiredOutputs(4);
  for (unsigned int i = 0; i < 4; ++i)
  {
    this->SetNthOutput(i, this->MakeOutput(i));
  }
}

void
DependentRenderingImageFilter::SetReferenceImage(const VolumeType * image)
{
  this->SetInput(image);
}

const VolumeType *
DependentRenderingImageFilter::GetReferenceImage() const
{
  return this->GetInput();
}

void
DependentRenderingImageFilter::SetDependentImage(const VolumeType * image)
{
  this->SetInput("DependentImage", const_cast<VolumeType *>(image));
}

const VolumeType *
DependentRenderingImageFilter::GetDependentImage() const
{
  return static_cast<const VolumeType *>(this->ProcessObject::GetInput("DependentImage"));
}

void
DependentRenderingImageFilter::SetTransform(const TransformType * transform)
{
  if (m_Transform != transform)
  {
    m_Transform = transform;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetClipBox(const BoxType & box)
{
  if (box != m_ClipBox)
  {
    m_ClipBox = box;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetCutBox(const BoxType & box)
{
  if (box != m_CutBox)
  {
    m_CutBox = box;
    this->Modified();
  }
}

void
DependentRenderingImageFilter::SetPhong(const PhongParameters & phong)
{
  m_Phong = phong;
  this->Modified();
}

RGBAImageType *
DependentRenderingImageFilter::GetReferenceOutput()
{
  return dynamic_cast<RGBAImageType *>(this->ProcessObject::GetOutput(0));
}

RGBAImageType *
DependentRenderingImageFilter::GetDependentOutput()
{
  return dynamic_cast<RGBAImageType *>(this->ProcessObject::GetOutput(1));
}

FloatImageType *
DependentRenderingImageFilter::GetTerminationDepthOutput()
{
  return dynamic_cast<FloatImageType *>(this->ProcessObject::GetOutput(2));
}

PointImageType *
DependentRenderingImageFilter::GetTerminationPointOutput()
{
  return dynamic_cast<PointImageType *>(this->ProcessObject::GetOutput(3));
}

itk::DataObject::Pointer
DependentRenderingImageFilter::MakeOutput(DataObjectPointerArraySizeType idx)
{
  switch (idx)
  {
    case 2:
      return FloatImageType::New().GetPointer();
    case 3:
      return PointImageType::New().GetPointer();
    default:
      return RGBAImageType::New().GetPointer();
  }
}

itk::ModifiedTimeType
DependentRenderingImageFilter::GetMTime() const
{
  itk::ModifiedTimeType t = Superclass::GetMTime();
  auto consider = [&t](const itk::Object * o) {
    if (o)
    {
      t = std::max(t, o->GetMTime());
    }
  };
  consider(m_Camera);
  consider(m_ReferenceTransferFunction);
  consider(m_DependentTransferFunction);
  consider(m_Transform);
  return t;
}

std::vector<Vector3d>
DependentRenderingImageFilter::DomainCorners(const VolumeType * image)
{
  const auto region = image->GetLargestPossibleRegion();
  std::vector<Vector3d> corners;
  for (unsigned int c = 0; c < 8; ++c)
  {
    itk::ContinuousIndex<double, 3> index;
    for (unsigned int a = 0; a < 3; ++a)
    {
      const double first = static_cast<double>(region.GetIndex(a));
      index[a] = (c >> a) & 1u ? first + static_cast<double>(region.GetSize(a)) - 1.0 : first;
    }
    VolumeType::PointType p;
    image->TransformContinuousIndexToPhysicalPoint(index, p);
    corners.push_back({ { p[0], p[1], p[2] } });
  }
  return corners;
}

void
DependentRenderingImageFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!m_Camera)
  {
    itkExceptionMacro("no camera set");
  }
  if (!m_ReferenceTransferFunction)
  {
    itkExceptionMacro("no reference transfer function set");
  }
  if (!(m_Step > 0.0) || !std::isfinite(m_Step))
  {
    itkExceptionMacro("step must be a positive number of mm, got " << m_Step);
  }
  if (!(m_Threshold > 0.0 && m_Threshold <= 1.0))
  {
    itkExceptionMacro("threshold must be in (0, 1], got " << m_Threshold);
  }
  if (m_Size[0] == 0 || m_Size[1] == 0)
  {
    itkExceptionMacro("picture size must be at least 1x1");
  }
  if (std::isnan(m_SearchDepth) || m_SearchDepth < 0.0)
  {
    itkExceptionMacro("search depth must be a non-negative number of mm, got " << m_SearchDepth);
  }
  for (double b : m_ClipBox)
  {
    if (std::isnan(b))
    {
      itkExceptionMacro("clip box bounds must not be NaN");
    }
  }
  for (double b : m_CutBox)
  {
    if (std::isnan(b))
    {
      itkExceptionMacro("cut box bounds must not be NaN");
    }
  }
  if (m_Mode != ModeEnum::Reference)
  {
    if (!this->GetDependentImage())
    {
      itkExceptionMacro("mode " << m_Mode << " needs a dependent image");
    }
    if (!m_DependentTransferFunction)
    {
      itkExceptionMacro("mode " << m_Mode << " needs a dependent transfer function");
    }
  }
}

void
DependentRenderingImageFilter::GenerateOutputInformation()
{
  const VolumeType * reference = this->GetReferenceImage();
  if (!reference)
  {
    itkExceptionMacro("no reference image set");
  }
  if (m_Camera.IsNull())
  {
    itkExceptionMacro("no camera set");
  }
  try
  {
    m_Frame = m_Camera->ComputeFrame(DomainCorners(reference), static_cast<unsigned int>(m_Size[0]),
                                     static_cast<unsigned int>(m_Size[1]));
  }
  catch (const std::invalid_argument & e)
  {
    itkExceptionMacro(<< e.what());
  }
  itk::ImageRegion<2> region;
  region.SetSize(m_Size);
  const double spacing[2] = { m_Frame.PixelSpacing, m_Frame.PixelSpacing };
  for (unsigned int i = 0; i < 4; ++i)
  {
    auto * out = dynamic_cast<itk::ImageBase<2> *>(this->ProcessObject::GetOutput(i));
    out->SetLargestPossibleRegion(region);
    out->SetSpacing(spacing);
    itk::ImageBase<2>::PointType origin;
    origin.Fill(0.0);
    out->SetOrigin(origin);
    itk::ImageBase<2>::DirectionType direction;
    direction.SetIdentity();
    out->SetDirection(direction);
  }
}

void
DependentRenderingImageFilter::GenerateInputRequestedRegion()
{
  for (const auto & name : this->GetInputNames())
  {
    auto * input = dynamic_cast<VolumeType *>(this->ProcessObject::GetInput(name));
    if (input)
    {
      input->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

void
DependentRenderingImageFilter::EnlargeOutputRequestedRegion(itk::DataObject *)
{
  for (unsigned int i = 0; i < 4; ++i)
  {
    this->ProcessObject::GetOutput(i)->SetRequestedRegionToLargestPossibleRegion();
  }
}

void
DependentRenderingImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << m_Size << '\n'
     << indent << "Step: " << m_Step << " mm\n"
     << indent << "OpacityFloors: " << m_ReferenceOpacityFloor << ", " << m_DependentOpacityFloor << " per mm\n"
     << indent << "Threshold: " << m_Threshold << '\n'
     << indent << "Shading: " << (m_Shading ? "on" : "off") << '\n'
     << indent << "Mode: " << m_Mode << '\n'
     << indent << "DepthLimit: " << m_DepthLimit << '\n'
     << indent << "EmptySpaceSkipping: " << (m_EmptySpaceSkipping ? "on" : "off") << '\n'
     << indent << "Vectorized: " << (m_Vectorized ? "on" : "off") << '\n'
     << indent << "SearchDepth: " << m_SearchDepth << " mm\n"
     << indent << "DependentCompositing: " << m_DependentCompositing << '\n';
}

} // namespace depvr
