// depvr render, bench and pick: one command line, run in stages (depvrRenderInternal.h): the
// options declared and checked, the inputs read, the transfer functions and the renderer built;
// then the bench loop, the picked ray, or the render and its files.
#include "depvrRenderInternal.h"

#include "depvrCLI.h"
#include "depvrCommands.h"
#include "depvrScene.h"
#include <iostream>

namespace depvr
{
using render_detail::Clock;
using render_detail::PickRequest;
using render_detail::RenderOptions;
using render_detail::RenderPlan;

namespace
{
/** depvr bench: the configured pipeline handed to the bench loop. */
int
RunBenchStage(const RenderOptions & o, RenderPlan & plan, BenchOptions & bench)
{
  auto picture = [&o, &plan](const RGBAImageType * referenceImage,
                             const RGBAImageType * dependentImage) -> RGBImageType::Pointer {
    return render_detail::MakePicture(o, plan, referenceImage, dependentImage);
  };
  BenchContext context{
    plan.Renderer,    plan.RenderCamera, plan.Reference, plan.Dependent, plan.Transform,
    plan.RefFunction, plan.DepFunction,  picture,        plan.Threads,   render_detail::Since(plan.StartRead)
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
  std::cout << render_detail::PickJson(result, u, v, plan.Reference,
                                       plan.NeedDependent ? plan.Dependent.GetPointer() : nullptr,
                                       plan.Transform)
                 .dump(2)
            << std::endl;
  return kExitSuccess;
}

int
RunRenderBenchOrPick(const std::vector<std::string> & args, BenchOptions * bench, PickRequest * pick)
{
  RenderOptions o;
  CLI::App app(pick ? "Print as JSON what the ray of one pixel meets: termination point, voxels, values."
                    : (bench ? "Benchmark rendering: a turntable of frames, optionally the time-vs-error table."
                             : "Render a reference and a dependent volume (dependent rendering, DESIGN.md)."),
               pick ? "depvr pick" : (bench ? "depvr bench" : "depvr render"));
  render_detail::DeclareRenderOptions(app, o, bench, pick);
  if (!ParseArguments(app, ExpandScene(app, args)))
  {
    return kExitSuccess;
  }
  const auto startAll = Clock::now();

  RenderPlan plan;
  render_detail::CheckRenderOptions(o, bench, pick, plan);
  render_detail::ReadRenderInputs(o, plan);
  render_detail::BuildTransferFunctions(o, plan);
  render_detail::ConfigureRenderer(o, plan);
  if (bench)
  {
    return RunBenchStage(o, plan, *bench);
  }
  if (pick)
  {
    return RunPickStage(plan);
  }
  return render_detail::RenderAndWrite(o, plan, startAll);
}
} // namespace

int
RunRender(const std::vector<std::string> & args)
{
  return RunRenderOrBench(args, nullptr);
}

int
RunRenderOrBench(const std::vector<std::string> & args, BenchOptions * bench)
{
  return RunRenderBenchOrPick(args, bench, nullptr);
}

int
RunPick(const std::vector<std::string> & args)
{
  PickRequest pick;
  return RunRenderBenchOrPick(args, nullptr, &pick);
}

} // namespace depvr
