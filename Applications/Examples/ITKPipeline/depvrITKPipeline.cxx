// Example 1: read an MRI and a PET, register the PET to the MRI, render and fuse them (HSV), and
// write the picture and the termination depth map: `depvr register` + `depvr render` in one
// ITK program on the installed library (find_package(depvr 0.2)).
#include "depvrRenderScene.h"
#include "depvrRigidRegistration.h"
#include "depvrVolumeIO.h"
#include "itkAffineTransform.h"
#include <exception>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 5)
  {
    std::cerr << "usage: depvrITKPipeline MRI PET OUT.png DEPTH.nrrd" << std::endl;
    return 2;
  }
  try
  {
    const auto start = depvr::SceneClock::now();
    depvr::VolumeType::Pointer mri = depvr::ReadVolume(argv[1]);
    depvr::VolumeType::Pointer pet = depvr::ReadVolume(argv[2]);

    // Mattes mutual information, versor rigid transform: MRI point -> PET point.
    auto registration = depvr::RigidRegistration::New();
    registration->SetFixedImage(mri);
    registration->SetMovingImage(pet);
    registration->Update();
    auto transform = itk::AffineTransform<double, 3>::New();
    transform->SetCenter(registration->GetTransform()->GetCenter());
    transform->SetMatrix(registration->GetTransform()->GetMatrix());
    transform->SetTranslation(registration->GetTransform()->GetTranslation());

    // The render as `depvr render` states it; the volumes are the ones in memory.
    depvr::RenderDescription d;
    d.Reference = argv[1];
    d.Dependent = argv[2];
    d.ReferenceImage = mri;
    d.DependentImage = pet;
    d.TransformObject = transform;
    d.Size = "256x256";
    d.Azimuth = 30.0;
    d.Elevation = 15.0;
    d.Output = argv[3];
    d.OutDepth = argv[4];
    depvr::RenderPlan plan = depvr::PrepareRender(d, depvr::RenderCommand::Render);
    depvr::RenderResult result = depvr::RunPreparedRender(d, plan);
    depvr::WriteRenderResult(d, plan, result, start);
    std::cout << "wrote " << argv[3] << " and " << argv[4] << std::endl;
    return 0;
  }
  catch (const std::exception & e)
  {
    std::cerr << "depvrITKPipeline: error: " << e.what() << std::endl;
    return 1;
  }
}
