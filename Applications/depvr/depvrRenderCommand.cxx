// depvr render, bench and pick: the command line parsed into a render description (the option
// table of Modules/Scene), prepared and run there; then the bench loop, the picked ray, or the
// render's files.
#include "depvrBench.h"
#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrRenderOptionTable.h"
#include "depvrRenderScene.h"
#include "depvrSceneFile.h"
#include <iostream>

namespace depvr
{
namespace
{
/** depvr bench: the prepared pipeline handed to the bench loop. */
int
RunBenchStage(const RenderDescription & d, RenderPlan & plan, BenchOptions & bench)
{
  auto picture = [&d, &plan](const RGBAImageType * referenceImage,
                             const RGBAImageType * dependentImage) -> RGBImageType::Pointer {
    return MakePicture(d, plan, referenceImage, dependentImage);
  };
  BenchContext context{
    plan.Renderer,    plan.RenderCamera, plan.Reference, plan.Dependent, plan.Transform,
    plan.RefFunction, plan.DepFunction,  picture,        plan.Threads,   MillisecondsSince(plan.StartRead)
  };
  return RunBenchLoop(context, bench);
}

/** depvr pick: the ray of one pixel, as JSON on stdout. */
int
RunPickStage(const RenderPlan & plan)
{
  const auto u = static_cast<unsigned int>(plan.PickPixel[0]),
             v = static_cast<unsigned int>(plan.PickPixel[1]);
  const auto result = plan.Renderer->Pick(u, v);
  std::cout << PickJson(result, u, v, plan.Reference, plan.NeedDependent ? plan.Dependent.GetPointer() : nullptr,
                        plan.Transform)
                 .dump(2)
            << std::endl;
  return kExitSuccess;
}

int
RunRenderBenchOrPick(const std::vector<std::string> & args, RenderCommand command, BenchOptions * bench)
{
  RenderDescription d;
  CLI::App app(command == RenderCommand::Pick
                 ? "Print as JSON what the ray of one pixel meets: termination point, voxels, values."
                 : (command == RenderCommand::Bench
                      ? "Benchmark rendering: a turntable of frames, optionally the time-vs-error table."
                      : "Render a reference and a dependent volume (dependent rendering, DESIGN.md)."),
               command == RenderCommand::Pick ? "depvr pick"
                                              : (command == RenderCommand::Bench ? "depvr bench" : "depvr render"));
  std::function<void(CLI::App &)> benchOptions;
  RenderCommandChecks checks;
  if (bench)
  {
    benchOptions = [bench](CLI::App & a) { AddBenchOptions(a, *bench); };
    checks.CheckOptions = [bench] {
      CheckBenchOptions(*bench);
      return std::vector<std::pair<std::string, std::string>>{ { "--json", bench->Json },
                                                               { "--accuracy-csv", bench->AccuracyCsv },
                                                               { "--accuracy-plot", bench->AccuracyPlot },
                                                               { "--vtk-picture", bench->VtkPicture } };
    };
  }
  AddRenderOptions(app, d, command, benchOptions);
  if (!ParseArguments(app, ExpandScene(app, args)))
  {
    return kExitSuccess;
  }
  const auto start = SceneClock::now();
  if (bench && bench->Accuracy)
  {
    checks.GroundTruthOption = "--accuracy";
  }
  RenderPlan plan = PrepareRender(d, command, checks);
  if (bench)
  {
    return RunBenchStage(d, plan, *bench);
  }
  if (command == RenderCommand::Pick)
  {
    return RunPickStage(plan);
  }
  RenderResult result = RunPreparedRender(d, plan);
  WriteRenderResult(d, plan, result, start);
  return kExitSuccess;
}
} // namespace

int
RunRender(const std::vector<std::string> & args)
{
  return RunRenderBenchOrPick(args, RenderCommand::Render, nullptr);
}

int
RunRenderOrBench(const std::vector<std::string> & args, BenchOptions * bench)
{
  return RunRenderBenchOrPick(args, bench ? RenderCommand::Bench : RenderCommand::Render, bench);
}

int
RunPick(const std::vector<std::string> & args)
{
  return RunRenderBenchOrPick(args, RenderCommand::Pick, nullptr);
}

} // namespace depvr
