// depvr-view's program: arguments, the pair, the window, the benchmark (depvrViewerApp.h).
#include "depvrViewerApp.h"

#include "depvrCommandLineParsing.h"
#include "depvrError.h"
#include "depvrITKErrorText.h"
#include "depvrRenderOptionTable.h"
#include "depvrSceneFile.h"
#include "depvrViewerBenchmark.h"
#include "depvrViewerWindow.h"
#include "itkMacro.h"
#include <QApplication>
#include <QTimer>
#include <fstream>
#include <iostream>

namespace depvr
{
namespace
{
int
Fail(int status, std::string message)
{
  const auto nl = message.find('\n');
  if (nl != std::string::npos)
    message = message.substr(0, nl);
  std::cerr << "depvr: error: " << message << std::endl;
  return status;
}
} // namespace

bool
ParseViewerArguments(const std::vector<std::string> & args, RenderDescription & d, ViewerOptions & options)
{
  CLI::App app("The interactive viewer: the 3D dependent rendering and the fused axial, coronal and sagittal\n"
               "slices, with a linked cursor (docs/viewer.md). Takes every option of depvr render but its\n"
               "output files; File > Save scene writes the JSON that depvr render --scene reads.",
               "depvr view");
  AddRenderOptions(app, d, RenderCommand::View);
  app.add_flag("--benchmark", options.Benchmark,
               "scripted drags of the 3D view, maximised: frames per second and release-to-refined time as JSON");
  app.add_option("--benchmark-size", options.BenchmarkSize, "WxH of the 3D view in the benchmark")->capture_default_str();
  app.add_option("--benchmark-cycles", options.BenchmarkCycles, "drags in the benchmark")->capture_default_str();
  app.add_option("--benchmark-moves", options.BenchmarkMoves, "mouse moves per drag")->capture_default_str();
  app.add_option("--benchmark-rest", options.BenchmarkRest,
                 "ms the mouse rests before each release (a rest of 100 ms or more starts the refine)")
    ->capture_default_str();
  app.add_option("--benchmark-json", options.BenchmarkJson, "also write the benchmark's JSON to this file");
  app.add_option("--grab", options.Grab, "save a picture of the whole window (.png) once the 3D view is refined, then quit");
  if (!ParseArguments(app, ExpandScene(app, args)))
    return false;
  if (options.BenchmarkCycles < 1 || options.BenchmarkMoves < 2)
    throw UserError("--benchmark-cycles", "at least one drag of at least two moves");
  if (options.BenchmarkRest < 0 || options.BenchmarkRest > 60000)
    throw UserError("--benchmark-rest", "must be 0 to 60000 ms");
  ParseSize(options.BenchmarkSize);
  if (!options.Grab.empty())
    CheckOutputPath(options.Grab, "--grab", true, false);
  return true;
}

int
RunViewer(int argc, char * argv[])
{
  const std::vector<std::string> args(argv + 1, argv + argc);
  RenderDescription d;
  ViewerOptions options;
  auto session = std::make_unique<ViewerSession>();
  try
  {
    if (!ParseViewerArguments(args, d, options))
      return 0;
    if (!d.Reference.empty())
      session->Open(d);
  }
  catch (const CLI::ParseError & e)
  {
    return Fail(2, std::string(e.get_name() == "RequiredError" ? "missing option" : "options") + ": " + e.what());
  }
  catch (const UserError & e)
  {
    return Fail(2, e.what());
  }
  catch (const itk::ExceptionObject & e)
  {
    return Fail(1, "internal: " + ITKErrorText(e));
  }
  catch (const std::exception & e)
  {
    return Fail(1, std::string("internal: ") + e.what());
  }
  if (options.Benchmark && !session->IsOpen())
    return Fail(2, "--benchmark: needs --reference and --dependent");

  QApplication app(argc, argv);
  ViewerWindow window(std::move(session));
  if (options.Benchmark)
  {
    const auto size = ParseSize(options.BenchmarkSize);
    const nlohmann::json result = RunViewerBenchmark(window, static_cast<unsigned int>(size[0]),
                                                     static_cast<unsigned int>(size[1]), options.BenchmarkCycles,
                                                     options.BenchmarkMoves, options.BenchmarkRest);
    std::cout << result.dump(2) << std::endl;
    if (!options.BenchmarkJson.empty())
      std::ofstream(options.BenchmarkJson) << result.dump(2) << "\n";
    return 0;
  }
  window.show();
  if (!options.Grab.empty())
  {
    QObject::connect(&window, &ViewerWindow::FrameShown, &window, [&window, &options](bool) {
      if (window.IsRefined())
      {
        window.grab().save(QString::fromStdString(options.Grab));
        window.close();
      }
    });
  }
  return app.exec();
}
} // namespace depvr
