// Example 2: depvr's fused picture in a VTK window that the mouse turns (trackball camera): the
// bridge follows the camera of the interactive renderer and its picture is drawn behind it.
// `depvrVTKViewer MRI PET [SECONDS]`: with SECONDS, the window closes itself after that time.
#include "depvrVTKImageConversion.h"
#include "depvrVolumeIO.h"
#include "vtkDependentRenderingFilter.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkImageActor.h"
#include "vtkImageMapper3D.h"
#include "vtkInteractorStyleTrackballCamera.h"
#include "vtkNew.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 3 && argc != 4)
  {
    std::cerr << "usage: depvrVTKViewer MRI PET [SECONDS]" << std::endl;
    return 2;
  }
  auto mri = depvr::VolumeToVTK(depvr::ReadVolume(argv[1]));
  auto pet = depvr::VolumeToVTK(depvr::ReadVolume(argv[2]));

  vtkNew<vtkRenderWindow> window;
  window->SetSize(384, 384);
  window->SetNumberOfLayers(2);
  vtkNew<vtkRenderer> picture; // layer 0: the bridge's picture
  picture->InteractiveOff();
  vtkNew<vtkRenderer> scene; // layer 1: the camera the mouse turns (it draws nothing itself)
  scene->SetLayer(1);
  window->AddRenderer(picture);
  window->AddRenderer(scene);

  // An anterior camera on the MRI's centre, seeing all of it (VTK world = LPS mm).
  double bounds[6];
  mri->GetBounds(bounds);
  vtkCamera * camera = scene->GetActiveCamera();
  const double c[3] = { 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5]) };
  camera->SetFocalPoint(c);
  camera->SetPosition(c[0], c[1] - 1000.0, c[2]);
  camera->SetViewUp(0, 0, 1);
  camera->ParallelProjectionOn();
  camera->SetParallelScale(0.6 * std::max(bounds[1] - bounds[0], bounds[5] - bounds[4]));

  vtkNew<depvr::vtkDependentRenderingFilter> bridge;
  bridge->SetInputData(0, mri);
  bridge->SetInputData(1, pet);
  bridge->SetCamera(camera);
  bridge->SetOutputSize(window->GetSize());
  vtkNew<vtkImageActor> actor;
  actor->GetMapper()->SetInputConnection(bridge->GetOutputPort(0));
  picture->AddActor(actor);
  picture->ResetCamera();

  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  interactor->SetInteractorStyle(style);
  interactor->SetRenderWindow(window);
  interactor->Initialize();
  if (argc == 4)
  {
    vtkNew<vtkCallbackCommand> close;
    close->SetCallback([](vtkObject * caller, unsigned long, void *, void *) {
      static_cast<vtkRenderWindowInteractor *>(caller)->TerminateApp();
    });
    interactor->AddObserver(vtkCommand::TimerEvent, close);
    interactor->CreateOneShotTimer(static_cast<unsigned long>(1000.0 * std::atof(argv[3])));
    window->Render();
    interactor->Start();
    std::cout << "rendered " << bridge->GetPictureOutput()->GetDimensions()[0] << "x"
              << bridge->GetPictureOutput()->GetDimensions()[1] << std::endl;
    return 0;
  }
  window->Render();
  interactor->Start();
  return 0;
}
