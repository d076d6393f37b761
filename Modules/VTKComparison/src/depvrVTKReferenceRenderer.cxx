#include "depvrVTKReferenceRenderer.h"

#include "depvrError.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMultiThreader.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>

namespace depvr
{
bool
VTKComparisonAvailable()
{
  return true;
}

void
CheckVTKComparison(const VolumeType * image)
{
  if (!std::getenv("DISPLAY"))
  {
    throw UserError("--vtk", "VTK's ray caster needs an X display: run under xvfb-run");
  }
  const auto & d = image->GetDirection();
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      if (a != b && std::abs(d(a, b)) > 1e-6)
      {
        throw UserError("--vtk", "the reference's direction is not diagonal; VTK's ray caster ignores directions");
      }
    }
  }
}

VTKRenderResult
RenderReferenceWithVTK(const VolumeType * image, const PiecewiseLinearTransferFunction & function,
                       const CameraFrame & frame, double sampleDistance, bool shading, const PhongParameters & phong,
                       unsigned int threads, unsigned int repeats)
{
  CheckVTKComparison(image);
  const auto size = image->GetLargestPossibleRegion().GetSize();
  const auto & d = image->GetDirection();
  int sign[3];
  for (int a = 0; a < 3; ++a)
  {
    sign[a] = d(a, a) < 0 ? -1 : 1;
  }
  // VTK image data in world (LPS) axes: flipped axes are reordered.
  vtkNew<vtkImageData> data;
  data->SetDimensions(static_cast<int>(size[0]), static_cast<int>(size[1]), static_cast<int>(size[2]));
  double origin[3];
  for (int a = 0; a < 3; ++a)
  {
    data->SetSpacing(image->GetSpacing()[0], image->GetSpacing()[1], image->GetSpacing()[2]);
    origin[a] = image->GetOrigin()[a] + (sign[a] < 0 ? -static_cast<double>(size[a] - 1) * image->GetSpacing()[a] : 0);
  }
  data->SetOrigin(origin);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(size[0] * size[1] * size[2]));
  const float * src = image->GetBufferPointer();
  float * dst = scalars->GetPointer(0);
  for (std::size_t z = 0; z < size[2]; ++z)
    for (std::size_t y = 0; y < size[1]; ++y)
      for (std::size_t x = 0; x < size[0]; ++x)
      {
        const std::size_t sx = sign[0] < 0 ? size[0] - 1 - x : x;
        const std::size_t sy = sign[1] < 0 ? size[1] - 1 - y : y;
        const std::size_t sz = sign[2] < 0 ? size[2] - 1 - z : z;
        const float v = src[sx + size[0] * (sy + size[1] * sz)];
        dst[x + size[0] * (y + size[1] * z)] = std::isfinite(v) ? v : 0.0f;
      }
  data->GetPointData()->SetScalars(scalars);

  vtkNew<vtkPiecewiseFunction> opacity;
  for (const auto & p : function.GetOpacityPoints())
    opacity->AddPoint(p.Value, p.Opacity);
  vtkNew<vtkColorTransferFunction> color;
  if (function.GetColorPoints().empty())
    color->AddRGBPoint(0.0, 1.0, 1.0, 1.0);
  for (const auto & p : function.GetColorPoints())
    color->AddRGBPoint(p.Value, p.Color[0], p.Color[1], p.Color[2]);
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  property->SetScalarOpacityUnitDistance(1.0); // opacity per mm, as depvr
  property->SetInterpolationTypeToLinear();
  property->SetShade(shading ? 1 : 0);
  property->SetAmbient(phong.Ambient);
  property->SetDiffuse(phong.Diffuse);
  property->SetSpecular(phong.Specular);
  property->SetSpecularPower(phong.Exponent);

  vtkMultiThreader::SetGlobalMaximumNumberOfThreads(static_cast<int>(threads));
  vtkNew<vtkFixedPointVolumeRayCastMapper> mapper;
  mapper->SetInputData(data);
  mapper->SetNumberOfThreads(static_cast<int>(threads));
  mapper->SetAutoAdjustSampleDistances(0);
  mapper->SetSampleDistance(static_cast<float>(sampleDistance));
  mapper->SetInteractiveSampleDistance(static_cast<float>(sampleDistance));
  mapper->SetImageSampleDistance(1.0f);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);

  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0, 0, 0);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(static_cast<int>(frame.Width), static_cast<int>(frame.Height));
  window->AddRenderer(renderer);
  vtkCamera * camera = renderer->GetActiveCamera();
  camera->ParallelProjectionOn();
  const double distance = 2000.0;
  camera->SetFocalPoint(frame.Center[0], frame.Center[1], frame.Center[2]);
  camera->SetPosition(frame.Center[0] - distance * frame.Direction[0], frame.Center[1] - distance * frame.Direction[1],
                      frame.Center[2] - distance * frame.Direction[2]);
  camera->SetViewUp(frame.Up[0], frame.Up[1], frame.Up[2]);
  camera->SetParallelScale(0.5 * frame.Height * frame.PixelSpacing);
  renderer->ResetCameraClippingRange();

  VTKRenderResult result;
  using Clock = std::chrono::steady_clock;
  auto start = Clock::now();
  window->Render();
  result.FirstMilliseconds = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  for (unsigned int r = 0; r < repeats; ++r)
  {
    volume->Modified();
    start = Clock::now();
    const std::clock_t cpu = std::clock();
    window->Render();
    result.Milliseconds.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    result.CpuMilliseconds.push_back(1000.0 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC);
  }
  vtkNew<vtkUnsignedCharArray> pixels;
  window->GetPixelData(0, 0, static_cast<int>(frame.Width) - 1, static_cast<int>(frame.Height) - 1, 0, pixels);
  auto picture = RGBImageType::New();
  RGBImageType::RegionType region;
  RGBImageType::SizeType pictureSize{ { frame.Width, frame.Height } };
  region.SetSize(pictureSize);
  picture->SetRegions(region);
  picture->Allocate();
  const unsigned char * p = pixels->GetPointer(0);
  for (unsigned int j = 0; j < frame.Height; ++j)
    for (unsigned int i = 0; i < frame.Width; ++i)
    {
      // VTK's rows run bottom to top.
      const unsigned char * q = p + 3 * (static_cast<std::size_t>(frame.Height - 1 - j) * frame.Width + i);
      auto & out = picture->GetBufferPointer()[static_cast<std::size_t>(j) * frame.Width + i];
      out[0] = q[0] / 255.0f;
      out[1] = q[1] / 255.0f;
      out[2] = q[2] / 255.0f;
    }
  result.Picture = picture;
  return result;
}

} // namespace depvr
