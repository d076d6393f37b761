// Example 3: depvr's window/level and gradient-weighting filters as ITK pipeline stages before the
// renderer: reference -> WindowLevelImageFilter -> GradientWeightingImageFilter -> render. The
// picture is `depvr render --ref-window 0.2,1 --gradient-weight 0.5`'s.
#include "depvrGradientWeightingImageFilter.h"
#include "depvrRenderScene.h"
#include "depvrVolumeIO.h"
#include "depvrWindowLevelImageFilter.h"
#include <exception>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 4)
  {
    std::cerr << "usage: depvrPreprocessingPipeline REFERENCE DEPENDENT OUT.png" << std::endl;
    return 2;
  }
  try
  {
    const auto start = depvr::SceneClock::now();
    depvr::VolumeType::Pointer reference = depvr::ReadVolume(argv[1]);

    using WindowType = depvr::WindowLevelImageFilter<depvr::VolumeType>;
    auto window = WindowType::New();
    window->SetInput(reference);
    window->SetLower(0.2);
    window->SetUpper(1.0);
    window->SetMode(depvr::WindowLevelEnums::Mode::Clamp);

    // Opacity follows the windowed value, weighted by the reference's gradient (thesis 5.2.4).
    auto weighting = depvr::GradientWeightingImageFilter::New();
    weighting->SetReferenceImage(reference);
    weighting->SetValueImage(window->GetOutput());
    weighting->SetWeight(0.5);
    weighting->Update();

    depvr::RenderDescription d;
    d.Reference = argv[1];
    d.Dependent = argv[2];
    d.ReferenceImage = weighting->GetOutput();
    d.Size = "200x160";
    d.Elevation = 25.0;
    d.Output = argv[3];
    depvr::RenderPlan plan = depvr::PrepareRender(d, depvr::RenderCommand::Render);
    depvr::RenderResult result = depvr::RunPreparedRender(d, plan);
    depvr::WriteRenderResult(d, plan, result, start);
    return 0;
  }
  catch (const std::exception & e)
  {
    std::cerr << "depvrPreprocessingPipeline: error: " << e.what() << std::endl;
    return 1;
  }
}
