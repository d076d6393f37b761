#include "vtkDependentRenderingFilter.h"

#include "depvrRenderScene.h"
#include "depvrVTKCameraPose.h"
#include "depvrVTKImageConversion.h"
#include "vtkCamera.h"
#include "vtkDataObject.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include <algorithm>
#include <exception>
#include <string>

namespace depvr
{
vtkStandardNewMacro(vtkDependentRenderingFilter);
vtkCxxSetObjectMacro(vtkDependentRenderingFilter, Camera, vtkCamera);
vtkCxxSetObjectMacro(vtkDependentRenderingFilter, Transform, vtkMatrix4x4);

vtkDependentRenderingFilter::vtkDependentRenderingFilter()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(4);
}

vtkDependentRenderingFilter::~vtkDependentRenderingFilter()
{
  this->SetCamera(nullptr);
  this->SetTransform(nullptr);
}

void
vtkDependentRenderingFilter::PrintSelf(ostream & os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Camera: " << static_cast<void *>(this->Camera) << "\n"
     << indent << "Transform: " << static_cast<void *>(this->Transform) << "\n"
     << indent << "OutputSize: " << this->OutputSize[0] << " " << this->OutputSize[1] << "\n"
     << indent << "Mode: " << m_Description.Mode << ", fusion: " << m_Description.Fusion << "\n";
}

void
vtkDependentRenderingFilter::SetDescription(const RenderDescription & description)
{
  m_Description = description;
  this->Modified();
}

vtkImageData *
vtkDependentRenderingFilter::GetPictureOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(PicturePort));
}
vtkImageData *
vtkDependentRenderingFilter::GetReferenceOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(ReferencePort));
}
vtkImageData *
vtkDependentRenderingFilter::GetDependentOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(DependentPort));
}
vtkImageData *
vtkDependentRenderingFilter::GetDepthOutput()
{
  return vtkImageData::SafeDownCast(this->GetOutputDataObject(DepthPort));
}

vtkMTimeType
vtkDependentRenderingFilter::GetMTime()
{
  // The interactor turns the camera, not the filter: the picture follows the camera's time.
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  if (this->Transform)
  {
    t = std::max(t, this->Transform->GetMTime());
  }
  return t;
}

int
vtkDependentRenderingFilter::FillInputPortInformation(int port, vtkInformation * info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  if (port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int
vtkDependentRenderingFilter::RequestInformation(vtkInformation *, vtkInformationVector **,
                                                vtkInformationVector * outputVector)
{
  const int w = std::max(1, this->OutputSize[0]);
  const int h = std::max(1, this->OutputSize[1]);
  for (int port = 0; port < this->GetNumberOfOutputPorts(); ++port)
  {
    vtkInformation * outInfo = outputVector->GetInformationObject(port);
    const int extent[6] = { 0, w - 1, 0, h - 1, 0, 0 };
    outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    if (port == PicturePort)
    {
      vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_UNSIGNED_CHAR, 3);
    }
    else
    {
      vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, port == DepthPort ? 1 : 4);
    }
  }
  return 1;
}

int
vtkDependentRenderingFilter::RequestUpdateExtent(vtkInformation *, vtkInformationVector ** inputVector,
                                                 vtkInformationVector *)
{
  // Rays cross the whole volumes, whatever part of the picture is asked for.
  for (int port = 0; port < 2; ++port)
  {
    if (inputVector[port]->GetNumberOfInformationObjects() > 0)
    {
      vtkInformation * inInfo = inputVector[port]->GetInformationObject(0);
      inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
                  inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
    }
  }
  return 1;
}

VolumeType::ConstPointer
vtkDependentRenderingFilter::InputVolume(vtkImageData * image, CachedVolume & cache)
{
  if (!image)
  {
    cache = CachedVolume();
    return nullptr;
  }
  if (cache.Image != image || cache.Time != image->GetMTime() || !cache.Volume)
  {
    cache.Volume = VolumeFromVTK(image);
    cache.Image = image;
    cache.Time = image->GetMTime();
  }
  return cache.Volume;
}

int
vtkDependentRenderingFilter::RequestData(vtkInformation *, vtkInformationVector ** inputVector,
                                         vtkInformationVector * outputVector)
{
  try
  {
    RenderDescription d = m_Description;
    d.ReferenceImage = this->InputVolume(vtkImageData::GetData(inputVector[0]), m_ReferenceCache);
    d.DependentImage = this->InputVolume(
      inputVector[1]->GetNumberOfInformationObjects() > 0 ? vtkImageData::GetData(inputVector[1]) : nullptr,
      m_DependentCache);
    if (!d.ReferenceImage)
    {
      throw std::invalid_argument("no reference volume on input port 0");
    }
    d.Reference = d.Reference.empty() ? "vtk-reference" : d.Reference;
    if (d.DependentImage && d.Dependent.empty())
    {
      d.Dependent = "vtk-dependent";
    }
    d.Output.clear();
    d.OutReference.clear();
    d.OutDependent.clear();
    d.OutDepth.clear();
    d.OutTermination.clear();
    d.Transform.clear();
    d.TransformObject = nullptr;
    if (this->Transform)
    {
      auto t = AffineTransformType::New();
      AffineTransformType::MatrixType m;
      AffineTransformType::OutputVectorType offset;
      for (unsigned int i = 0; i < 3; ++i)
      {
        for (unsigned int j = 0; j < 3; ++j)
        {
          m[i][j] = this->Transform->GetElement(i, j);
        }
        offset[i] = this->Transform->GetElement(i, 3);
      }
      t->SetMatrix(m);
      t->SetOffset(offset);
      d.TransformObject = t;
    }
    const int w = std::max(1, this->OutputSize[0]);
    const int h = std::max(1, this->OutputSize[1]);
    d.Size = std::to_string(w) + "x" + std::to_string(h);
    VTKCameraPose pose;
    if (this->Camera)
    {
      pose = PoseFromVTKCamera(this->Camera, static_cast<unsigned int>(h));
      d.View = "anterior";
      d.Azimuth = pose.Azimuth;
      d.Elevation = pose.Elevation;
      d.Zoom = 1.0;
    }
    // The bench's checks: the command line's, without an output picture file.
    RenderPlan plan = PrepareRender(d, RenderCommand::Bench);
    if (this->Camera)
    {
      ApplyPose(pose, plan.RenderCamera);
    }
    RenderResult result = RunPreparedRender(d, plan);

    vtkImageData::GetData(outputVector, PicturePort)->ShallowCopy(PictureToVTK(result.Picture));
    if (result.Reference)
    {
      vtkImageData::GetData(outputVector, ReferencePort)->ShallowCopy(RGBAToVTK(result.Reference));
    }
    if (result.Dependent)
    {
      vtkImageData::GetData(outputVector, DependentPort)->ShallowCopy(RGBAToVTK(result.Dependent));
    }
    if (result.Depth)
    {
      vtkImageData::GetData(outputVector, DepthPort)->ShallowCopy(MapToVTK(result.Depth));
    }
    return 1;
  }
  catch (const std::exception & e)
  {
    vtkErrorMacro(<< "depvr: " << e.what());
    return 0;
  }
}

} // namespace depvr
