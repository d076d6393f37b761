#ifndef vtkDependentRenderingFilter_h
#define vtkDependentRenderingFilter_h

#include "depvrRenderDescription.h"
#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h"

class vtkCamera;
class vtkMatrix4x4;

namespace depvr
{
/** \class vtkDependentRenderingFilter
 * \brief depvr's dependent rendering as a VTK algorithm: the picture of `depvr render`, bit for
 * bit, with the camera of a VTK application.
 *
 * Inputs: port 0 the reference volume (vtkImageData, one component, any scalar type, cast to
 * float), port 1 the dependent volume (optional: the reference mode needs none). Their origin,
 * spacing and direction matrix are their LPS geometry (VTK world coordinates are LPS millimetres
 * here, as in ITK; see VolumeToVTK). SetTransform: the 4x4 matrix that maps a reference point to
 * the dependent point (as `depvr register`'s transform; default: identity).
 *
 * Camera: SetCamera (e.g. a renderer's active camera, so that the picture follows the
 * interactor): its direction of projection, view up, focal point (the picture's centre) and
 * parallel scale (half the picture's height, mm) or, in perspective, its view angle at the focal
 * distance; depvr renders orthographically (PoseFromVTKCamera). Without a camera the description's
 * view, azimuth, elevation and zoom frame the reference as the command line does.
 *
 * Every other parameter (mode, fusion, transfer functions, step, threshold, shading, window, ...)
 * is the RenderDescription's (GetDescription(), the command line's option texts and defaults);
 * its file names, size and camera members are ignored. SetOutputSize: the picture's width and
 * height in pixels (default 512 x 512).
 *
 * Outputs (vtkImageData, VTK's row order: row 0 at the bottom): port 0 the picture (3 x unsigned
 * char RGB, what `depvr render -o` writes), port 1 the reference's intermediate image and port 2
 * the dependent's (4 x float, premultiplied linear RGBA), port 3 the termination depth (float,
 * mm along the ray from the frame's plane; NaN where a ray terminates nowhere). Errors (a bad
 * option, a missing input) are reported with vtkErrorMacro and leave the outputs empty.
 *
 * \code
 * auto bridge = vtkSmartPointer<depvr::vtkDependentRenderingFilter>::New();
 * bridge->SetInputData(0, mri);            // vtkImageData
 * bridge->SetInputData(1, pet);
 * bridge->SetCamera(renderer->GetActiveCamera());
 * bridge->GetDescription().Fusion = "weighted";
 * bridge->Update();
 * imageActor->SetInputData(bridge->GetOutput(0));
 * \endcode
 * \ingroup depvrVTKBridge
 * \sa RenderDescription, PrepareRender, RunPreparedRender, PoseFromVTKCamera, VolumeToVTK */
class vtkDependentRenderingFilter : public vtkImageAlgorithm
{
public:
  /** The output ports. */
  enum Port : int
  {
    PicturePort = 0,
    ReferencePort = 1,
    DependentPort = 2,
    DepthPort = 3
  };

  /** A new filter (VTK's reference counting; hold it in a vtkSmartPointer). */
  static vtkDependentRenderingFilter *
  New();
  vtkTypeMacro(vtkDependentRenderingFilter, vtkImageAlgorithm);
  /** Prints the camera, the size and the transform (VTK's PrintSelf). */
  void
  PrintSelf(ostream & os, vtkIndent indent) override;

  /** The camera the picture is seen with; nullptr (default): the description's named view. */
  virtual void
  SetCamera(vtkCamera * camera);
  /** The camera set, or nullptr. */
  vtkGetObjectMacro(Camera, vtkCamera);

  /** Reference point -> dependent point (LPS mm); nullptr (default): the identity. */
  virtual void
  SetTransform(vtkMatrix4x4 * transform);
  /** The transform set, or nullptr. */
  vtkGetObjectMacro(Transform, vtkMatrix4x4);

  /** Width and height of the picture in pixels, each at least 1 (default 512, 512). */
  vtkSetVector2Macro(OutputSize, int);
  /** Width and height of the picture in pixels. */
  vtkGetVector2Macro(OutputSize, int);

  /** The render's other parameters, the command line's texts and defaults (RenderDescription);
   * call Modified() after changing them. */
  RenderDescription &
  GetDescription()
  {
    return m_Description;
  }
  /** Replaces the render's parameters (and marks the filter modified). */
  void
  SetDescription(const RenderDescription & description);

  /** The picture (port 0), the intermediate images (1, 2), the termination depth (3). */
  vtkImageData *
  GetPictureOutput();
  /** The reference's intermediate image (port 1). */
  vtkImageData *
  GetReferenceOutput();
  /** The dependent's intermediate image (port 2). */
  vtkImageData *
  GetDependentOutput();
  /** The termination depth in mm (port 3). */
  vtkImageData *
  GetDepthOutput();

  /** The latest of the filter's, the camera's and the transform's modification times. */
  vtkMTimeType
  GetMTime() override;

protected:
  vtkDependentRenderingFilter();
  ~vtkDependentRenderingFilter() override;

  /** Both ports take vtkImageData; port 1 (the dependent) is optional. */
  int
  FillInputPortInformation(int port, vtkInformation * info) override;
  /** The outputs' extents (the output size) and scalar types. */
  int
  RequestInformation(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  /** The whole input volumes, whatever part of the picture is asked for. */
  int
  RequestUpdateExtent(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;
  /** Converts the inputs (again only when they changed), renders, and fills the four outputs. */
  int
  RequestData(vtkInformation *, vtkInformationVector **, vtkInformationVector *) override;

private:
  vtkDependentRenderingFilter(const vtkDependentRenderingFilter &) = delete;
  void
  operator=(const vtkDependentRenderingFilter &) = delete;

  struct CachedVolume;
  /** The input of a port as an ITK volume, converted again only when the input changed. */
  VolumeType::ConstPointer
  InputVolume(vtkImageData * image, CachedVolume & cache);

  vtkCamera * Camera = nullptr;
  vtkMatrix4x4 * Transform = nullptr;
  int OutputSize[2] = { 512, 512 };
  RenderDescription m_Description;
  struct CachedVolume
  {
    vtkImageData * Image = nullptr;
    vtkMTimeType Time = 0;
    VolumeType::ConstPointer Volume;
  };
  CachedVolume m_ReferenceCache, m_DependentCache;
};

} // namespace depvr

#endif
